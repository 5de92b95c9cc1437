"""`lnss visibility --format both|hdf5-deflate`: DIR/observation.h5 against the CSVs of the same run.
Oracle: the CLI's schedule.csv, intervals.csv and timeline.csv, read with the csv module; the
HDF5 file read with h5py (python3-h5py, an independent reader of the format). Values compare
with ==: the HDF5 columns hold the quantized values the CSV prints."""
import csv

import numpy as np
import pytest

from conftest import DURATION_DAYS, SCENES, run_cli

h5py = pytest.importorskip("h5py")

FLOATS = ("t_s", "cn0_dbhz", "range_m", "range_rate_mps", "off_boresight_deg", "tx_azimuth_deg",
          "rx_off_boresight_deg", "tx_gain_dbi", "rx_gain_dbi")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("fmt", ["both", "hdf5-deflate"])
def test_observation_h5_holds_the_csv_values(tmp_path, fmt):
    csv_dir = tmp_path / "csv"
    run_cli("visibility", "--scene", SCENES / "elfo.toml", "--out", csv_dir, "--duration-days", DURATION_DAYS,
            "--format", "both")
    out = tmp_path / fmt
    run_cli("visibility", "--scene", SCENES / "elfo.toml", "--out", out, "--duration-days", DURATION_DAYS, "--format", fmt)
    assert (out / "schedule.csv").exists() == (fmt == "both")
    with h5py.File(out / "observation.h5", "r") as f:
        assert f.attrs["format"] == b"lnss-observation-h5/1"
        assert f.attrs["schedule_format"] == b"lnss-schedule/3"
        assert f.attrs["step_s"] == 60.0
        s, iv, tl = f["schedule"][:], f["intervals"][:], f["timeline"][:]
    sched = rows(csv_dir / "schedule.csv")
    assert len(s) == len(sched) > 1000
    for name in FLOATS:
        np.testing.assert_array_equal(s[name], [float(r[name]) for r in sched], err_msg=name)
    np.testing.assert_array_equal(s["prn"], [int(r["prn"]) for r in sched])
    np.testing.assert_array_equal(s["visible"], [int(r["visible"]) for r in sched])
    assert [b.decode() for b in s["block"]] == [r["block"] for r in sched]
    assert [b.decode() for b in s["system"]] == [r["system"] for r in sched]
    ivc = rows(csv_dir / "intervals.csv")
    assert len(iv) == len(ivc)
    for name in ("start_t_s", "stop_t_s", "duration_s"):
        np.testing.assert_array_equal(iv[name], [float(r[name]) for r in ivc], err_msg=name)
    tlc = rows(csv_dir / "timeline.csv")
    np.testing.assert_array_equal(tl["visible_count"], [int(r["visible_count"]) for r in tlc])
    assert [b.decode() for b in tl["empty_cause"]] == [r["empty_cause"] for r in tlc]
