"""Bad input raises the documented Python exceptions (docs/python.md, "Exceptions"): the C++
lnss::InputError as lnss.InputError (a ValueError) with the file, line and field the C++ error
names, and a usage error as lnss.UsageError. Each case's oracle is the C++ message (what the CLI
prints after 'lnss: input error: ')."""
import pytest

import lnss
from conftest import SCENES, run_cli


def scene_variant(tmp_path, old: str, new: str):
    text = (SCENES / "elfo.toml").read_text()
    assert old in text
    path = tmp_path / "scene.toml"
    path.write_text(text.replace(old, new))
    return path


def line_of(path, needle: str) -> int:
    return next(i for i, l in enumerate(path.read_text().splitlines(), 1) if needle in l)


def test_bad_scene_value_names_file_line_and_field(tmp_path):
    path = scene_variant(tmp_path, "beamwidth_3db_deg = 12.2", "beamwidth_3db_deg = -12.2")
    with pytest.raises(lnss.InputError) as err:
        lnss.load_scene(path, data_dirs=[SCENES])  # the scene's relative antenna files
    e = err.value
    assert isinstance(e, ValueError) and isinstance(e, lnss.Error)
    assert e.file == str(path)
    assert e.line == line_of(path, "beamwidth_3db_deg = -12.2")
    assert e.field == "receiver.beamwidth_3db_deg"
    assert "beamwidth" in e.expected
    assert e.message == str(e) and f"{path}:{e.line}: field 'receiver.beamwidth_3db_deg'" in e.message


def test_every_problem_of_a_scene_is_listed(tmp_path):
    path = scene_variant(tmp_path, "step_s = 60.0", 'step_s = "abc"')
    with pytest.raises(lnss.InputError) as err:
        lnss.load_scene(path, data_dirs=[SCENES])
    e = err.value
    assert (e.field, e.line) == ("scenario.step_s", line_of(path, 'step_s = "abc"'))
    assert len(e.problems) >= 2 and all(p.startswith(str(path)) for p in e.problems)


def test_missing_scene_file():
    with pytest.raises(lnss.InputError) as err:
        lnss.load_scene("/nonexistent/scene.toml")
    assert err.value.file == "/nonexistent/scene.toml" and err.value.line == 0


def test_unknown_satellite_names_the_field(elfo_scene):
    with pytest.raises(lnss.InputError) as err:
        lnss.visibility(elfo_scene, "NRHO")
    assert err.value.field == "satellite" and "ELFO" in err.value.expected
    with pytest.raises(lnss.InputError) as err:
        lnss.states(elfo_scene, "G99", [0.0])
    assert err.value.field == "satellite"


def test_bad_schedule_file_names_its_line_and_field(cli_visibility, tmp_path):
    rows = (cli_visibility / "schedule.csv").read_text().splitlines()
    fields = rows[3].split(",")
    fields[5] = "loud"  # cn0_dbhz
    rows[3] = ",".join(fields)
    bad = tmp_path / "schedule.csv"
    bad.write_text("\n".join(rows) + "\n")
    with pytest.raises(lnss.InputError) as err:
        lnss.filter(bad, "CSAC", 5)
    assert (err.value.file, err.value.line, err.value.field) == (str(bad), 4, "cn0_dbhz")


def test_usage_errors(elfo_scene):
    with pytest.raises(lnss.UsageError):
        lnss.states(elfo_scene, "ELFO", [0.0], frame="ITRF")  # Earth-centred, about the Moon
    with pytest.raises(lnss.UsageError):
        lnss.visibility(elfo_scene, engine="raytrace")
    with pytest.raises(lnss.UsageError):
        lnss.filter("unused.csv", "CSAC", 0)  # m >= 1, checked before the file is read
    with pytest.raises(lnss.InputError) as err:
        lnss.filter("unused.csv", "CSAC", 5, clock_states=4)
    assert err.value.field == "clock_states"


def test_bad_epoch_names_the_field():
    with pytest.raises(lnss.InputError) as err:
        lnss.Epoch("2025-13-09T00:00:00")
    assert err.value.field == "month"
    with pytest.raises(lnss.InputError):
        lnss.Epoch("2025-11-09", "UT2")
