#!/usr/bin/env bash
# Whether a node's 15 populations cost less to touch in 15 adjacent lines (blocks of 8 nodes
# with their populations together, AoSoA) than in the Field's 15 scattered lines, for the
# block's x-face nodes that the interface fill, the walls and the restriction's stores touch
# (jobs/line_layout.cpp says what is timed). Built here with the project's flags, run on one
# core alone and then on both cores at once (two copies, as two ranks share the memory
# bandwidth), with the ceiling from ../shared/tools/roofline before and after.
# Usage: jobs/bench_line_layout.sh        (~1 min, ~400 MB per copy)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/jobs/bench_common.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"${CXX:-c++}" -O3 -march=native -std=c++17 -o "$work/line_layout" "$root/jobs/line_layout.cpp"
before=$(ceiling 2 double)
echo "== one copy (core 0)"
taskset -c 0 "$work/line_layout"
echo "== two copies at once (cores 0 and 1)"
taskset -c 0 "$work/line_layout" > "$work/a" &
taskset -c 1 "$work/line_layout" > "$work/b"
wait
sed 's/^/core 0: /' "$work/a"
sed 's/^/core 1: /' "$work/b"
after=$(ceiling 2 double)
echo "d3q15 ceiling (2 threads, double) before ${before} after ${after} MLUPS"
