"""Shared fixtures of the lnss Python tests: the ELFO scene over a short span, and the lnss
CLI's outputs on that same scene (the oracle of the bit-for-bit tests)."""
import json
import os
import pathlib
import subprocess

import pytest

import lnss

SOURCE_DIR = pathlib.Path(os.environ.get("LNSS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCENES = SOURCE_DIR / "scenes"
CLI = pathlib.Path(os.environ.get("LNSS_CLI", SOURCE_DIR / "build" / "bin" / "lnss"))
#: The short ELFO run of the CLI tests (tests/cli/test_visibility_cli.cpp): 6 h at 60 s.
DURATION_DAYS = 0.25


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """Runs build/bin/lnss with `args`; fails the test on a non-zero exit."""
    r = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


@pytest.fixture(scope="session")
def elfo_scene() -> lnss.Scene:
    return lnss.load_scene(SCENES / "elfo.toml", duration_days=DURATION_DAYS)


@pytest.fixture(scope="session")
def elfo_observation(elfo_scene) -> lnss.Observation:
    return lnss.visibility(elfo_scene, "ELFO")


@pytest.fixture(scope="session")
def cli_visibility(tmp_path_factory) -> pathlib.Path:
    """`lnss visibility` on the same scene and span: DIR with summary.json and the CSVs."""
    out = tmp_path_factory.mktemp("cli_visibility")
    run_cli("visibility", "--scene", SCENES / "elfo.toml", "--out", out, "--duration-days", DURATION_DAYS)
    return out


def read_json(path: pathlib.Path) -> dict:
    with open(path) as f:
        return json.load(f)
