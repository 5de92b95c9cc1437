"""The package's own contract: version, epochs and scales, array layouts (no copies), pandas."""
import numpy as np
import pytest

import lnss
from conftest import SCENES


def test_version_is_the_project_version():
    import re
    cmake = (SCENES.parent / "CMakeLists.txt").read_text()
    assert lnss.__version__ == re.search(r"project\(lnss VERSION ([0-9.]+)", cmake).group(1)


def test_epoch_scales_and_round_trips():
    # Oracles: TT = TAI + 32.184 s exactly; TAI - UTC = 37 s since 2017 (IERS Bulletin C);
    # GPST = TAI - 19 s.
    t = lnss.Epoch("2025-11-09T00:00:00", "UTC")
    assert t.iso("TAI") == "2025-11-09T00:00:37.000"
    assert t.iso("TT") == "2025-11-09T00:01:09.184"
    assert t.iso("GPST") == "2025-11-09T00:00:18.000"
    assert t.tai_minus_utc_s == 37.0
    assert lnss.Epoch("2025-11-09T00:01:09.184", "TT") == t
    assert lnss.Epoch("2025-11-09T00:01:09.184 TT") == t  # a suffix beats the default scale
    assert lnss.Epoch.parse("2025-313T00:00:00Z") == t  # day of year
    jd1, jd2 = t.to_jd2("TT")
    assert lnss.Epoch.from_jd2(jd1, jd2, "TT") - t == pytest.approx(0.0, abs=1e-6)
    later = t.add_seconds(86400.5)
    assert later - t == 86400.5 and later > t
    assert later.iso("UTC", 1) == "2025-11-10T00:00:00.5"
    assert t.calendar("UTC") == (2025, 11, 9, 0, 0, 0.0)


def test_scene_properties(elfo_scene):
    assert elfo_scene.lnss_names == ["ELFO"]
    assert len(elfo_scene.gnss_names) == 31 and elfo_scene.gnss_names[0] == "G01"
    assert elfo_scene.duration_s == 21600.0 and elfo_scene.step_s == 60.0
    assert elfo_scene.start == lnss.Epoch("2025-11-09T00:00:00")
    assert elfo_scene.provenance["files"][0]["role"] == "scene"


def test_arrays_are_not_copies(elfo_observation):
    s = elfo_observation.schedule
    assert not s.flags.owndata and type(s.base).__name__ == "PyCapsule"  # the C++ buffer itself
    assert s.dtype.names[:6] == ("t_s", "epoch", "prn", "block", "system", "visible")
    assert s.dtype["range_m"] == np.float64 and s.dtype["visible"] == np.bool_
    st = lnss.states(lnss.load_scene(SCENES / "elfo.toml", duration_days=0.01), "moon", np.arange(3) * 60.0)
    assert st.shape == (3, 6) and st.flags.c_contiguous and not st.flags.owndata


def test_proper_time_arrays_are_views(elfo_scene):
    p = lnss.proper_time(elfo_scene)
    assert p.t_s.shape == p.tau_minus_tt_s.shape == (361,)
    assert not p.tau_minus_tt_s.flags.owndata
    assert p.summary["samples"] == 361


def test_trajectory(elfo_scene):
    tr = lnss.propagate(elfo_scene)  # "LNSS": the scene's only one
    assert tr.name == "ELFO" and tr.frame == "MoonInertial" and len(tr) == 361
    assert tr.states.shape == (361, 6) and tr.t_s[-1] == 21600.0
    assert tr.epochs[0] == tr.start == elfo_scene.start
    np.testing.assert_array_equal(tr.state(tr.epochs[7]), tr.states[7])  # exact at the nodes
    with pytest.raises(lnss.CoverageError):
        tr.state(tr.stop.add_seconds(1.0))


def test_schedule_frame_has_text_columns(elfo_observation):
    pytest.importorskip("pandas")
    df = elfo_observation.schedule_frame()
    assert list(df.columns[:3]) == ["utc", "t_s", "epoch"]
    assert set(df["block"].unique()) <= {"IIR", "IIR-M", "IIF", "III"}
    assert len(df) == len(elfo_observation.schedule)


def test_help_is_documented():
    for f in (lnss.load_scene, lnss.states, lnss.propagate, lnss.visibility, lnss.filter, lnss.study,
              lnss.proper_time, lnss.read_oem, lnss.write_orbits, lnss.Epoch, lnss.Observation.write,
              lnss.Trajectory.write_oem, lnss.Epoch.iso):
        assert f.__doc__ and len(f.__doc__) > 40, f


def test_stub_declares_every_public_name():
    import ast
    import pathlib
    stub = pathlib.Path(lnss.__file__).with_suffix(".pyi")
    tree = ast.parse(stub.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    declared |= {t.id for n in tree.body if isinstance(n, (ast.AnnAssign,)) for t in [n.target]}
    assert set(lnss.__all__) <= declared, set(lnss.__all__) - declared
    assert (stub.parent / "py.typed").exists()
