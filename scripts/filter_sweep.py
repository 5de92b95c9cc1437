#!/usr/bin/python3
"""Run `lnss filter` over orbits x clocks x m and collect one table (the input of the paper
comparison, issue 6 item 7, and of `lnss study`).

Reads VIS/<orbit>/schedule.csv (the outputs of `lnss visibility --scene scenes/<orbit>.toml
--out VIS/<orbit>`), writes OUT/<orbit>-<clock>-m<m>/{summary.json,timeseries.csv} and
OUT/table.csv with one row per run: orbit, clock, m, rms_bias_us, rms_drift_ns_per_s,
lunar_uere_m (Monte Carlo means) and their standard deviations over the runs.

Usage: /usr/bin/python3 scripts/filter_sweep.py VIS OUT [--orbits elfo,nrho,llo,pco]
       [--clocks CSAC,MAC,PRS-10,RAFS,DSAC] [--m 1,5,30,60] [--runs N] [--true-clock paper]
       [--series-every 10] [--lnss build/bin/lnss]
"""
import argparse
import csv
import json
import os
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("vis")
    ap.add_argument("out")
    ap.add_argument("--orbits", default="elfo,nrho,llo,pco")
    ap.add_argument("--clocks", default="CSAC,MAC,PRS-10,RAFS,DSAC")
    ap.add_argument("--m", default="1,5,30,60")
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--true-clock", default="paper", choices=["paper", "stochastic"])
    ap.add_argument("--series-every", type=int, default=10, help="timeseries.csv decimation (default 10)")
    ap.add_argument("--lnss", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin", "lnss"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for orbit in a.orbits.split(","):
        schedule = os.path.join(a.vis, orbit, "schedule.csv")
        for clock in a.clocks.split(","):
            for m in a.m.split(","):
                out = os.path.join(a.out, f"{orbit}-{clock}-m{m}")
                cmd = [a.lnss, "filter", "--schedule", schedule, "--clock", clock, "--m", m, "--out", out,
                       "--runs", str(a.runs), "--seed", str(a.seed), "--true-clock", a.true_clock,
                       "--series-every", str(a.series_every)]
                r = subprocess.run(cmd, capture_output=True, text=True)
                if r.returncode != 0:
                    sys.stderr.write(r.stdout + r.stderr)
                    sys.exit(r.returncode)
                with open(os.path.join(out, "summary.json")) as f:
                    s = json.load(f)
                mc = s["monte_carlo"]
                rows.append({"orbit": orbit, "clock": s["clock"], "m": s["m"],
                             "rms_bias_us": s["rms_bias_us"], "rms_bias_us_std": mc["rms_bias_us"]["std"],
                             "rms_drift_ns_per_s": s["rms_drift_ns_per_s"],
                             "rms_drift_ns_per_s_std": mc["rms_drift_ns_per_s"]["std"],
                             "lunar_uere_m": s["lunar_uere_m"], "lunar_uere_m_std": mc["lunar_uere_m"]["std"],
                             "runs": s["runs"], "true_clock": s["true_clock"]})
                print(f"{orbit:5s} {clock:7s} m={m:>3s}: rms bias {s['rms_bias_us']:.4g} us, "
                      f"drift {s['rms_drift_ns_per_s']:.4g} ns/s, lunar UERE {s['lunar_uere_m']:.4g} m")
    tmp = os.path.join(a.out, "table.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, os.path.join(a.out, "table.csv"))


if __name__ == "__main__":
    main()
