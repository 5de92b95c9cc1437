#!/usr/bin/env python3
"""A visibility timeline and a timing-filter error, plotted with matplotlib (Agg, no display).

Top: how many GPS satellites the LNSS receiver tracks at each epoch, with the access
intervals of every PRN as bars. Bottom: the clock-bias error of the timing filter (CSAC,
m = 5) and its 3-sigma envelope.

    python3 examples/python/plot_timeline.py --out elfo_timeline.png
    python3 examples/python/plot_timeline.py --scene scenes/pco.toml --duration-days 1 --out pco.png
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import lnss  # noqa: E402


def main() -> None:
    here = pathlib.Path(__file__).resolve().parents[2]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=here / "scenes" / "elfo.toml")
    ap.add_argument("--satellite", default="LNSS", help="LNSS satellite (default: the scene's only one)")
    ap.add_argument("--duration-days", type=float, default=3.0, help="span [days] (default 3)")
    ap.add_argument("--clock", default="CSAC")
    ap.add_argument("--m", type=int, default=5)
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("timeline.png"))
    args = ap.parse_args()

    scene = lnss.load_scene(args.scene, duration_days=args.duration_days)
    obs = lnss.visibility(scene, args.satellite)
    run = lnss.filter(obs, clock=args.clock, m=args.m)
    tl, iv, ser = obs.timeline, obs.intervals, run.series
    hours = 1 / 3600.0

    fig, (ax0, ax1, ax2) = plt.subplots(3, 1, figsize=(11, 8), sharex=True,
                                        gridspec_kw={"height_ratios": [1, 1.4, 1.4]})
    ax0.step(tl["t_s"] * hours, tl["visible_count"], where="post", lw=0.8, color="tab:blue")
    ax0.axhline(4, color="grey", lw=0.6, ls="--")
    ax0.set_ylabel("visible GPS")
    s = obs.summary
    ax0.set_title(f"{obs.satellite}: >= 1 visible {s['visible_ge1_percent']:.1f} %, >= 4 visible "
                  f"{s['visible_ge4_percent']:.1f} %, max ECOP {s['max_ecop_s']:.0f} s")
    prns = sorted(set(int(p) for p in iv["prn"]))
    for row, prn in enumerate(prns):
        sel = iv[iv["prn"] == prn]
        ax1.broken_barh(list(zip(sel["start_t_s"] * hours, sel["duration_s"] * hours)), (row - 0.4, 0.8), color="tab:green")
    ax1.set_yticks(range(len(prns)), [f"G{p:02d}" for p in prns], fontsize=6)
    ax1.set_ylabel("access intervals")
    us = 1e6 / 299792458.0  # metres of clock bias -> microseconds
    ax2.plot(ser["t_s"] * hours, ser["bias_error_m"] * us, lw=0.7, label="bias error")
    ax2.fill_between(ser["t_s"] * hours, -ser["bias_3sigma_m"] * us, ser["bias_3sigma_m"] * us, color="tab:orange",
                     alpha=0.3, label="3 sigma")
    ax2.set_ylim(-5 * np.median(ser["bias_3sigma_m"]) * us, 5 * np.median(ser["bias_3sigma_m"]) * us)
    ax2.set_ylabel("clock bias error [us]")
    ax2.set_xlabel(f"hours since {obs.start}")
    ax2.set_title(f"timing filter {args.clock}, m = {args.m}: RMS bias {run.summary['rms_bias_us']:.4f} us, "
                  f"lunar UERE {run.summary['lunar_uere_m']:.2f} m")
    ax2.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"plot_timeline: {args.out}")


if __name__ == "__main__":
    main()
