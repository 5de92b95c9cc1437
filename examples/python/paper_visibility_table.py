#!/usr/bin/env python3
"""The paper's visibility table (max ECOP, >= 1 and >= 4 GPS satellites visible) for the four
orbits of scenes/paper.toml, beside the paper's STK figures, and one timing cell: the CSAC
clock's RMS bias at m = 5 (the paper's all-white error model) on each orbit's own timeline.

    python3 examples/python/paper_visibility_table.py                   # 61 days (~15 s)
    python3 examples/python/paper_visibility_table.py --duration-days 2 --out table.json

Everything is computed by lnss (lnss.visibility, lnss.filter): the same pipeline as
`lnss visibility` and `lnss filter`; the paper's values are quoted from its Tables 3 and 4
(DESIGN.md, "Numbers from the paper"; STK + MATLAB, approximate).
"""
import argparse
import json
import pathlib
import time

import lnss

# The paper's figures (max ECOP [s], >= 1 visible [%], >= 4 visible [%], CSAC RMS bias at m = 5 [us]).
PAPER = {
    "ELFO": (3360, 99.2, 92.1, 0.0405),
    "NRHO": (420, 99.9, 92.9, 0.0383),
    "LLO": (2880, 61.5, 55.6, 0.0679),
    "PCO": (3900, 98.1, 90.8, 0.0408),
}


def main() -> None:
    here = pathlib.Path(__file__).resolve().parents[2]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=here / "scenes" / "paper.toml", help="scene (default: the paper's)")
    ap.add_argument("--duration-days", type=float, default=None, help="span [days] (default: the scene's, 61)")
    ap.add_argument("--out", type=pathlib.Path, help="also write the table as JSON")
    args = ap.parse_args()

    scene = lnss.load_scene(args.scene, duration_days=args.duration_days)
    rows = []
    for name in scene.lnss_names:
        t0 = time.perf_counter()
        obs = lnss.visibility(scene, name)
        run = lnss.filter(obs, clock="CSAC", m=5, error_model="paper")
        s = obs.summary
        rows.append({"orbit": name, "max_ecop_s": s["max_ecop_s"], "visible_ge1_percent": s["visible_ge1_percent"],
                     "visible_ge4_percent": s["visible_ge4_percent"], "csac_m5_rms_bias_us": run.summary["rms_bias_us"],
                     "wall_s": time.perf_counter() - t0})

    days = scene.duration_s / 86400.0
    print(f"Visibility over {days:g} days from {scene.start} ({scene.file}); paper values in brackets\n")
    print("| orbit | max ECOP [s] | >= 1 visible [%] | >= 4 visible [%] | CSAC RMS bias m = 5 [us] |")
    print("|---|---|---|---|---|")
    for r in rows:
        p = PAPER.get(r["orbit"])
        ref = (lambda i, f: f" ({p[i]:{f}})") if p else (lambda i, f: "")
        print(f"| {r['orbit']} | {r['max_ecop_s']:.0f}{ref(0, '.0f')} | {r['visible_ge1_percent']:.1f}{ref(1, '.1f')} "
              f"| {r['visible_ge4_percent']:.1f}{ref(2, '.1f')} | {r['csac_m5_rms_bias_us']:.4f}{ref(3, '.4f')} |")
    if args.out:
        args.out.write_text(json.dumps({"duration_days": days, "rows": rows, "paper": PAPER}, indent=2) + "\n")


if __name__ == "__main__":
    main()
