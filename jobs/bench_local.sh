#!/usr/bin/env bash
# Kernel speed as a fraction of the memory-bandwidth ceiling measured in the same run
# (../shared/tools/roofline), on 1 and 2 local ranks.
# Usage: jobs/bench_local.sh [CELLS] [STEPS] [PRECISION]   (defaults 160 20 double)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cells=${1:-160}
steps=${2:-20}
precision=${3:-double}
source "$root/jobs/bench_common.sh"
for ranks in 1 2; do
  ceiling=$(ceiling "$ranks" "$precision")
  mlups=$(mpirun "${flags[@]}" -np "$ranks" "$bin" bench --cells "$cells" --steps "$steps" \
            --precision "$precision" --repeat 5 | sed -n 's/^mlups=//p')
  awk -v r="$ranks" -v m="$mlups" -v c="$ceiling" -v n="$cells" -v p="$precision" 'BEGIN {
    printf "ranks=%d cells=%d^3 precision=%s mlups=%.1f ceiling=%.1f fraction=%.2f\n", r, n, p, m, c, m / c }'
done
