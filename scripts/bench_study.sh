#!/usr/bin/env bash
# Times the whole default study (scenes/paper.toml: 4 orbits x 5 clocks x m = 1, 5, 30, 60,
# 61 days, propagation included) N times and prints each run's wall time and stages
# (study_log.json) and the median wall time. Usage: bash scripts/bench_study.sh [N] [extra args]
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-3}
shift || true
BIN=${BUILD_DIR:-build}/bin/lnss
walls=()
for i in $(seq 1 "$N"); do
  out=$(mktemp -d)
  start=$(date +%s%N)
  "$BIN" study --out "$out" --quiet "$@"
  end=$(date +%s%N)
  wall=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.3f", (b - a) / 1e9}')
  walls+=("$wall")
  printf 'run %d: %.2f s wall; stages: %s\n' "$i" "$wall" \
    "$(tr -d '\n ' < "$out/study_log.json")"
  rm -rf "$out"
done
printf '%s\n' "${walls[@]}" | sort -n | awk '{a[NR]=$1} END {printf "median wall over %d runs: %.2f s (load average now: %s)\n", NR, a[int((NR+1)/2)], "'"$(cut -d' ' -f1-3 /proc/loadavg)"'"}'
