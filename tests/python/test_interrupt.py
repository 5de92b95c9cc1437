"""Long calls release the GIL and stop at Ctrl-C (docs/python.md, "Interrupts"): SIGINT sent
to this process during a 61-day LLO propagation with RKF7(8) (~2.5 s of work; the scene's
default ABM takes ~0.9 s, too close to the 0.5 s signal) raises KeyboardInterrupt within the
50 ms polling slice (asserted with a 0.5 s margin for a loaded machine)."""
import os
import signal
import threading
import time

import pytest

import lnss
from lnss import _lnss
from conftest import SCENES


@pytest.fixture(scope="module")
def llo_scene(tmp_path_factory):
    # 61 days of the LLO with RKF7(8): the slowest propagation a shipped scene can ask for.
    text = (SCENES / "llo.toml").read_text().replace('model = "numerical"', 'model = "numerical"\nintegrator = "rkf78"', 1)
    assert 'integrator = "rkf78"' in text
    path = tmp_path_factory.mktemp("interrupt") / "llo_rkf78.toml"
    path.write_text(text)
    return lnss.load_scene(path, data_dirs=[SCENES])


def test_sigint_interrupts_a_long_call_promptly(llo_scene):
    t0 = time.perf_counter()
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        lnss.propagate(llo_scene, "LLO")
    raised_s = time.perf_counter() - t0
    timer.join()
    assert 0.5 <= raised_s < 1.0, raised_s
    # The abandoned worker finishes in the background; wait for it so later timings are clean.
    assert _lnss._abandoned_workers() >= 1
    _lnss._join_abandoned()
    assert _lnss._abandoned_workers() == 0
    # The scene is still usable.
    assert len(lnss.propagate(llo_scene, "LLO", step_s=86400.0)) == 62


def test_long_call_releases_the_gil(llo_scene):
    done = threading.Event()
    result = {}

    def work():
        result["traj"] = lnss.propagate(llo_scene, "LLO", step_s=600.0)
        done.set()

    t = threading.Thread(target=work)
    spins = 0
    t.start()
    t0 = time.perf_counter()
    while not done.is_set():
        spins += 1  # Python code runs here while the propagation runs in C++
        time.sleep(0.001)
    elapsed = time.perf_counter() - t0
    t.join()
    assert elapsed > 0.5 and spins > 100, (elapsed, spins)
    assert result["traj"].name == "LLO"
