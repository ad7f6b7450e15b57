#!/usr/bin/env bash
# Set up, build, and run the default study end to end: the paper's base case
# (configs/default.xml: the Jinyu bridge, rho = 0.07 with the next-nearest
# neighbour, year 8, the default mix, the 24-DOF truck with its seat, wind
# U = 17.6 m/s, 600 s) through `btwsim run`, which prints the comfort table
# (the paper's Table 6 shape) and the mid-span peaks; then the plots.
# Extra arguments go to `btwsim run` (e.g. --set traffic.occupancy=0.15).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$root/build" -j"$(nproc)" --target btwsim >/dev/null
cd "$root"
out=build/default.out
./build/btwsim run configs/default.xml -o "$out" "$@"
# plots beside the folder, not in it: btwsim replaces only folders holding
# nothing but what it wrote (docs/outputs-folder.md)
plots=build/default_plots
mkdir -p "$plots"
/usr/bin/python3 tools/plot_run.py "$out" -o "$plots/run" >/dev/null 2>&1
/usr/bin/python3 tools/plot_spacetime.py "$out/spacetime.csv" "$plots/spacetime.png" >/dev/null
echo "tables: $out/crossings.csv, $out/classes.csv, $out/summary.json; plots: $plots/run_*.png, $plots/spacetime.png"
