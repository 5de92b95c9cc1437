"""Python results against the lnss CLI's outputs on the same scene, bit for bit: the oracle is
build/bin/lnss run on scenes/elfo.toml over 6 h (the CLI tests' short ELFO run). Floats are
compared with ==: the binding calls the pipeline functions the CLI calls, and the CLI's files
hold round-trip (or column-quantized) decimal text of the same doubles."""
import csv
import json

import numpy as np
import pytest

import lnss
from conftest import DURATION_DAYS, SCENES, read_json, run_cli

SCHEDULE_FLOATS = ("t_s", "cn0_dbhz", "range_m", "range_rate_mps", "off_boresight_deg", "tx_azimuth_deg",
                   "rx_off_boresight_deg", "tx_gain_dbi", "rx_gain_dbi")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def without_times(summary: dict) -> dict:
    s = dict(summary)
    s.pop("stage_times_s", None)  # wall times differ from run to run
    return s


def test_visibility_summary_equals_cli_summary_json(elfo_observation, cli_visibility):
    cli = read_json(cli_visibility / "summary.json")
    assert without_times(elfo_observation.summary) == without_times(cli)
    assert set(elfo_observation.summary["stage_times_s"]) <= set(cli["stage_times_s"])


def test_schedule_array_equals_cli_schedule_csv(elfo_observation, cli_visibility):
    rows = read_csv(cli_visibility / "schedule.csv")
    s = elfo_observation.schedule
    assert len(s) == len(rows) > 1000
    for name in SCHEDULE_FLOATS:
        np.testing.assert_array_equal(s[name], np.array([float(r[name]) for r in rows]), err_msg=name)
    np.testing.assert_array_equal(s["prn"], [int(r["prn"]) for r in rows])
    np.testing.assert_array_equal(s["visible"], [r["visible"] == "1" for r in rows])
    assert [b.decode() for b in s["block"]] == [r["block"] for r in rows]
    assert [b.decode() for b in s["system"]] == [r["system"] for r in rows]
    utc = elfo_observation.epoch_utc()
    assert [utc[e] for e in s["epoch"]] == [r["utc"] for r in rows]


def test_schedule_frame_equals_cli_schedule_csv(elfo_observation, cli_visibility):
    pd = pytest.importorskip("pandas")
    cli = pd.read_csv(cli_visibility / "schedule.csv", float_precision="round_trip")
    df = elfo_observation.schedule_frame()
    for name in ("utc", "prn", "block", "system") + SCHEDULE_FLOATS:
        assert list(df[name]) == list(cli[name]), name
    assert list(df["visible"]) == list(cli["visible"] == 1)


def test_intervals_and_timeline_equal_cli_csvs(elfo_observation, cli_visibility):
    iv = read_csv(cli_visibility / "intervals.csv")
    a = elfo_observation.intervals
    assert len(a) == len(iv) > 0
    for name in ("start_t_s", "stop_t_s", "duration_s"):
        np.testing.assert_array_equal(a[name], [float(r[name]) for r in iv], err_msg=name)
    assert [(int(p), b.decode()) for p, b in zip(a["prn"], a["block"])] == [(int(r["prn"]), r["block"]) for r in iv]
    tl = read_csv(cli_visibility / "timeline.csv")
    t = elfo_observation.timeline
    np.testing.assert_array_equal(t["t_s"], [float(r["t_s"]) for r in tl])
    np.testing.assert_array_equal(t["visible_count"], [int(r["visible_count"]) for r in tl])
    np.testing.assert_array_equal(t["unblocked_count"], [int(r["unblocked_count"]) for r in tl])
    assert [c.decode() for c in t["empty_cause"]] == [r["empty_cause"] for r in tl]


def test_observation_write_gives_the_cli_files(elfo_observation, cli_visibility, tmp_path):
    elfo_observation.write(tmp_path)
    for name in ("schedule.csv", "intervals.csv", "timeline.csv"):
        assert (tmp_path / name).read_bytes() == (cli_visibility / name).read_bytes(), name
    assert without_times(read_json(tmp_path / "summary.json")) == without_times(read_json(cli_visibility / "summary.json"))


def test_filter_on_schedule_file_equals_cli_filter(cli_visibility, tmp_path):
    schedule = cli_visibility / "schedule.csv"
    run_cli("filter", "--schedule", schedule, "--clock", "CSAC", "--m", 5, "--out", tmp_path, "--seed", 3)
    r = lnss.filter(schedule, clock="CSAC", m=5, seed=3)
    assert r.summary == read_json(tmp_path / "summary.json")
    assert r.timeseries_csv() == (tmp_path / "timeseries.csv").read_text()
    ts = read_csv(tmp_path / "timeseries.csv")
    for name in ("t_s", "bias_error_m", "drift_error_mps", "bias_3sigma_m", "drift_3sigma_mps", "nees"):
        np.testing.assert_array_equal(r.series[name], [float(x[name]) for x in ts], err_msg=name)  # %.17g round-trips
    np.testing.assert_array_equal(r.series["satellites_used"], [int(x["satellites_used"]) for x in ts])


def test_filter_options_equal_cli_options(cli_visibility, tmp_path):
    schedule = cli_visibility / "schedule.csv"
    run_cli("filter", "--schedule", schedule, "--clock", "DSAC", "--m", 1, "--out", tmp_path, "--runs", 3,
            "--true-clock", "stochastic", "--error-model", "gps", "--clock-states", 3, "--eph-sigma-m", 2.5,
            "--no-range-rate", "--correlated-handling", "white")
    r = lnss.filter(schedule, "DSAC", 1, runs=3, true_clock="stochastic", error_model="gps", clock_states=3,
                    eph_sigma_m=2.5, range_rate=False, correlated_handling="white")
    assert r.summary == read_json(tmp_path / "summary.json")


def test_filter_on_observation_equals_cli_filter_with_the_white_model(elfo_observation, cli_visibility, tmp_path):
    # The timeline's plan carries the schedule's numbers (trackingPlanOf: scheduleRow); with the
    # all-white paper model its lines of sight add nothing, so every figure is the CLI's.
    run_cli("filter", "--schedule", cli_visibility / "schedule.csv", "--clock", "MAC", "--m", 5, "--out", tmp_path,
            "--error-model", "paper")
    cli = read_json(tmp_path / "summary.json")
    py = lnss.filter(elfo_observation, "MAC", 5, error_model="paper").summary
    for key in cli:
        if key not in ("provenance", "settings"):
            assert py[key] == cli[key], key
    assert py["settings"]["measurement"] == cli["settings"]["measurement"]
    assert py["settings"]["error_model"]["plan_has_lines_of_sight"] is True  # the file has none


def ephemeris_cli(*args) -> dict:
    return json.loads(run_cli("ephemeris", *args).stdout)


@pytest.mark.parametrize("name,center,frame", [("G05", "earth", "ICRF"), ("g13", "earth", "ITRF"),
                                               ("moon", "earth", "ICRF"), ("sun", "moon", "MoonME")])
def test_states_equal_cli_ephemeris(elfo_scene, name, center, frame):
    utc = "2025-11-09T03:25:00"
    flag = ["--body", name] if name in ("moon", "sun") else ["--satellite", name]
    cli = ephemeris_cli("--scene", SCENES / "elfo.toml", *flag, "--center", center, "--frame", frame, "--utc", utc)
    st = lnss.states(elfo_scene, name, [lnss.Epoch(utc)], frame=frame, center=center)
    assert st.shape == (1, 6) and st.dtype == np.float64
    assert list(st[0, :3]) == cli["position_m"] and list(st[0, 3:]) == cli["velocity_mps"]


def test_lnss_state_exact_equals_cli_ephemeris(elfo_scene):
    utc = "2025-11-09T01:00:00"
    cli = ephemeris_cli("--scene", SCENES / "elfo.toml", "--satellite", "ELFO", "--center", "moon", "--frame", "MoonME",
                        "--utc", utc)
    st = lnss.states(elfo_scene, "elfo", [utc], frame="MoonME", exact=True)
    assert list(st[0, :3]) == cli["position_m"] and list(st[0, 3:]) == cli["velocity_mps"]
    # Interpolated on the run's trajectory: a 60 s Hermite table, well under a metre here.
    interp = lnss.states(elfo_scene, "ELFO", [3600.0], frame="MoonME")
    assert np.max(np.abs(interp[0, :3] - st[0, :3])) < 1.0


def test_states_at_nodes_equal_the_trajectory_nodes(elfo_scene):
    traj = lnss.propagate(elfo_scene, "ELFO")
    st = lnss.states(elfo_scene, "ELFO", traj.t_s[:50], frame="ICRF")  # MoonInertial: the nodes' frame
    np.testing.assert_array_equal(st, traj.states[:50])


def test_proper_time_equals_cli_proper_time(elfo_scene, tmp_path):
    run_cli("proper-time", "--scene", SCENES / "elfo.toml", "--out", tmp_path, "--duration-days", DURATION_DAYS)
    cli = read_json(tmp_path / "summary.json")["satellites"]["ELFO"]
    p = lnss.proper_time(elfo_scene, "ELFO")
    assert p.summary == cli
    rows = read_csv(tmp_path / "proper_time.csv")
    assert len(p.t_s) == len(rows)
    np.testing.assert_array_equal(p.t_s, [float(r["t_s"]) for r in rows])
    for name in ("tau_minus_tt_s", "tau_minus_tt_periodic_s", "tau_minus_ltc_s", "tau_minus_ltc_periodic_s"):
        assert ["%.12e" % v for v in getattr(p, name)] == [r[name] for r in rows], name  # the CSV's 13 digits


def oem_data(path):
    """The OEM text without CREATION_DATE (the wall clock) and the originator line."""
    return [l for l in open(path).read().splitlines() if not l.startswith(("CREATION_DATE", "ORIGINATOR"))]


def test_write_orbits_equals_cli_orbit(elfo_scene, tmp_path):
    run_cli("orbit", "--scene", SCENES / "elfo.toml", "--out", tmp_path / "cli.oem", "--duration-days", DURATION_DAYS)
    summary = lnss.write_orbits(elfo_scene, tmp_path / "py.oem")
    assert oem_data(tmp_path / "py.oem") == oem_data(tmp_path / "cli.oem")
    assert summary["satellites"][0]["samples"] == 361
    # A Trajectory's own OEM reads back to the same table as the CLI's file.
    traj = lnss.propagate(elfo_scene, "ELFO")
    traj.write_oem(tmp_path / "traj.oem")
    (a,), (b,) = lnss.read_oem(tmp_path / "traj.oem"), lnss.read_oem(tmp_path / "cli.oem")
    assert a.name == b.name == "ELFO"
    np.testing.assert_array_equal(a.states, b.states)
    np.testing.assert_array_equal(a.t_s, traj.t_s)
    # OEM text is km to 1e-6 km (mm) and km/s to 1e-9 km/s.
    np.testing.assert_allclose(a.states[:, :3], traj.states[:, :3], rtol=0, atol=1e-3)


def test_study_equals_cli_results_json(elfo_scene, tmp_path):
    run_cli("study", "--scene", SCENES / "elfo.toml", "--duration-days", DURATION_DAYS, "--no-plots", "--quiet",
            "--out", tmp_path / "cli")
    cli = read_json(tmp_path / "cli" / "results.json")
    assert lnss.study(elfo_scene) == cli  # a temporary folder, removed afterwards
    py = lnss.study(elfo_scene, tmp_path / "py", clocks=["CSAC"], m=[5], reconcile=False)
    assert (tmp_path / "py" / "results.json").exists()
    (case,) = py["cases"]
    (same,) = [c for c in cli["cases"] if c["clock"] == "CSAC" and c["m"] == 5]
    assert case == same


def test_navigate_equals_cli_navigate(tmp_path):
    # The CLI navigation test's short run (tests/cli/test_navigate_cli.cpp): PCO, 1 day, 6 h settling.
    run_cli("navigate", "--scene", SCENES / "pco.toml", "--out", tmp_path, "--duration-days", 1, "--settle-s", 21600)
    cli = read_json(tmp_path / "summary.json")
    py = lnss.navigate(lnss.load_scene(SCENES / "pco.toml", duration_days=1), settle_s=21600)
    for d in (cli, py):
        d.pop("seconds_per_run")  # wall time
    assert py == cli


def test_coverage_equals_cli_summary_and_sites_csv(tmp_path):
    """lnss.coverage against `lnss coverage` on the shipped south-pole scene over 0.1 day: the
    summary (less wall times) equal; every sites.csv row equal to the array's row printed in
    sites.csv's own formats (the file rounds the metrics: %.6f, %.4f, %.5g, %.1f)."""
    scene = lnss.load_scene(SCENES / "south-pole.toml", duration_days=0.1)
    summary, sites = lnss.coverage(scene)
    out = tmp_path / "cov"
    run_cli("coverage", "--scene", SCENES / "south-pole.toml", "--out", out, "--duration-days", 0.1)
    cli = read_json(out / "summary.json")
    for s in (summary, cli):
        for k in ("coverage_s", "terrain_s", "uere_runs_s"):
            s.pop(k, None)
    assert summary == cli
    rows = read_csv(out / "sites.csv")
    assert len(rows) == len(sites) > 700
    formats = {"lat_deg": "%.6f", "lon_deg": "%.6f", "availability_ge1_percent": "%.4f", "availability_ge4_percent": "%.4f",
               "max_outage_s": "%.1f"}
    for row, site in zip(rows, sites):
        assert row["site"] == site["site"]
        for name in ("lat_deg", "lon_deg") + lnss.SITE_METRICS:
            assert row[name] == formats.get(name, "%.5g") % site[name], name
    with pytest.raises(lnss.InputError) as e:
        lnss.coverage(scene, terrain="dem")
    assert e.value.field == "shapes.moon"


def test_render_equals_cli_png(tmp_path):
    """lnss.render against `lnss render` on scenes/elfo.toml at 06:00 UTC (the README's picture,
    320 x 180): the PNG the CLI writes, decoded by matplotlib, equals the array pixel for pixel
    (the same SceneViews figure on the same OSMesa rasteriser)."""
    mpimg = pytest.importorskip("matplotlib.image")
    scene = lnss.load_scene(SCENES / "elfo.toml")
    img = lnss.render(scene, "2025-11-09T06:00:00", width=320, height=180)
    assert img.shape == (180, 320, 4) and img.dtype == np.uint8
    png = tmp_path / "r.png"
    run_cli("render", "--scene", SCENES / "elfo.toml", "--utc", "2025-11-09T06:00:00", "--width", 320, "--height", 180,
            "--out", png)
    cli = np.round(mpimg.imread(png) * 255).astype(np.uint8)
    np.testing.assert_array_equal(cli, img)
    with pytest.raises(lnss.UsageError):
        lnss.render(scene, "2025-11-09T06:00:00", view="sideways")


def test_visibility_without_rows_equals_cli_no_schedule(elfo_scene, tmp_path):
    # Oracle: `lnss visibility --no-schedule` on the same scene and span.
    out = tmp_path / "cli"
    run_cli("visibility", "--scene", SCENES / "elfo.toml", "--out", out, "--duration-days", DURATION_DAYS, "--no-schedule")
    obs = lnss.visibility(elfo_scene, "ELFO", rows="none")
    assert without_times(obs.summary) == without_times(read_json(out / "summary.json"))
    assert len(obs.schedule) == 0
    with pytest.raises(lnss.UsageError):
        obs.write(tmp_path / "py")
    obs.write(tmp_path / "py", schedule=False)
    assert not (tmp_path / "py" / "schedule.csv").exists()
    for name in ("intervals.csv", "timeline.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (out / name).read_bytes(), name
