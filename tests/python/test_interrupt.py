"""Long calls release the GIL and stop at Ctrl-C (docs/python.md, "Interrupts"): SIGINT sent
to this process during a 61-day LLO propagation (~3 s of work) raises KeyboardInterrupt within
the 50 ms polling slice (asserted with a 0.5 s margin for a loaded machine)."""
import os
import signal
import threading
import time

import pytest

import lnss
from lnss import _lnss
from conftest import SCENES


@pytest.fixture(scope="module")
def llo_scene():
    return lnss.load_scene(SCENES / "llo.toml")  # 61 days: the slowest orbit to propagate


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
