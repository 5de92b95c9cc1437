#!/usr/bin/env python3
"""Benchmark: a 61-day timeline's schedule to a numpy structured array, against the C++ time.

Issue 18's target: the conversion (Observation.schedule: one visibility::scheduleRow per row,
quantized as schedule.csv's columns, into a buffer numpy takes over without a copy) adds
< 10 % to the C++ time of the timeline. Measured here on scenes/elfo.toml (61 days, 60 s, every
unblocked line: ~1.4 M rows), best of --repeat runs of each:

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python_schedule.py --out bench_python.json

"C++ time" is two figures: the whole lnss.visibility call (propagation, meshes on first use,
tables, timeline) and the timeline stage alone (summary stage_times_s.visibility). For scale,
the schedule.csv the CLI writes from the same rows is timed too (Observation.write).
"""
import argparse
import json
import pathlib
import tempfile
import time

import lnss


def best(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = f()
        times.append(time.perf_counter() - t0)
    return min(times), r


def main() -> None:
    here = pathlib.Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=here / "scenes" / "elfo.toml")
    ap.add_argument("--duration-days", type=float, default=None, help="default: the scene's 61 days")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", type=pathlib.Path)
    args = ap.parse_args()

    scene = lnss.load_scene(args.scene, duration_days=args.duration_days)
    lnss.visibility(scene)  # builds the scene's meshes once (then reused, as in a notebook)
    visibility_s, obs = best(lambda: lnss.visibility(scene), args.repeat)
    timeline_s = obs.summary["stage_times_s"]["visibility"]
    schedule_s, sched = best(lambda: obs.schedule, args.repeat)
    frame_s = None
    try:
        import pandas  # noqa: F401
        frame_s, _ = best(lambda: obs.schedule_frame(), 1)
    except ImportError:
        pass
    with tempfile.TemporaryDirectory() as d:
        csv_s, _ = best(lambda: obs.write(d, schedule=True), 1)
    r = {
        "scene": str(scene.file), "duration_days": scene.duration_s / 86400.0, "rows": int(len(sched)),
        "array_mib": sched.nbytes / 2**20,
        "visibility_call_s": visibility_s, "timeline_stage_s": timeline_s,
        "schedule_to_numpy_s": schedule_s,
        "schedule_vs_visibility_call_percent": 100.0 * schedule_s / visibility_s,
        "schedule_vs_timeline_stage_percent": 100.0 * schedule_s / timeline_s,
        "schedule_frame_s": frame_s, "write_with_schedule_csv_s": csv_s,
        "repeat": args.repeat, "lnss_version": lnss.__version__,
    }
    print(json.dumps(r, indent=2))
    if args.out:
        args.out.write_text(json.dumps(r, indent=2) + "\n")


if __name__ == "__main__":
    main()
