#!/bin/sh
# Plots the designed 61-day L2 southern NRHO (tests/orbit/nrho/nrho_csv.cpp) in the
# Moon-inertial (ICRF axes) and Moon-centred Earth-Moon rotating frames: x-y, x-z and y-z
# projections, one PNG per frame. Needs gnuplot (Debian: apt-get install -y gnuplot-nox).
#   scripts/plot_nrho.sh BUILD_DIR OUT_DIR
# BUILD_DIR holds bin/nrho_csv (cmake --build BUILD_DIR --target nrho_csv). Outputs are not
# committed; they are products of this script.
set -eu
build=${1:?usage: plot_nrho.sh BUILD_DIR OUT_DIR}
out=${2:?usage: plot_nrho.sh BUILD_DIR OUT_DIR}
mkdir -p "$out"
"$build/bin/nrho_csv" "$out"
for frame in mci rot; do
  if [ "$frame" = mci ]; then title="Moon-inertial (ICRF axes)"; else title="Moon-centred Earth-Moon rotating"; fi
  gnuplot <<GP
set datafile separator ","
set terminal pngcairo size 1500,520 font ",10"
set output "$out/nrho_$frame.png"
set multiplot layout 1,3 title "L2 southern NRHO, 2025-11-09 + 61 d, $title frame [km]"
set size ratio -1
set grid
set xtics rotate by 45 right
unset key
# the Moon (R = 1737.4 km) as a filled circle at the origin
set object 1 circle at 0,0 size 1737.4 fc rgb "grey" fs solid 0.6 front
set xlabel "x"; set ylabel "y"; set title "x-y"
plot "$out/nrho_$frame.csv" every ::1 using 2:3 with lines lw 0.6 lc rgb "blue"
set xlabel "x"; set ylabel "z"; set title "x-z"
plot "$out/nrho_$frame.csv" every ::1 using 2:4 with lines lw 0.6 lc rgb "blue"
set xlabel "y"; set ylabel "z"; set title "y-z"
plot "$out/nrho_$frame.csv" every ::1 using 3:4 with lines lw 0.6 lc rgb "blue"
unset multiplot
GP
done
echo "wrote $out/nrho_mci.png and $out/nrho_rot.png"
