#!/usr/bin/env bash
# The multi-block step against its own levels stepped uncoupled and against one uniform level
# of as many updates (issue 3's overhead), on 1 and 2 local ranks, with the memory-bandwidth
# ceiling measured in the same run (../shared/tools/roofline). The three are timed in turn
# within each repeat (winglbm bench); the phase table shows where the two-level step spends
# its time.
# Usage: jobs/bench_two_level.sh [CELLS] [FINE_FRACTION] [STEPS] [REPEATS]
#   defaults 480 0.25 5 5: the paper's grid at L = 40 (coarse 240^3, fine block 121^3 = 3L);
#   memory ~9 GB (both the two-level grid and the one-level reference are held).
#   RANKS="1 2" (default) sets the rank counts; on a cluster node see jobs/slurm_bench_two_level.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cells=${1:-480}
fraction=${2:-0.25}
steps=${3:-5}
repeats=${4:-5}
source "$root/jobs/bench_common.sh"
for ranks in ${RANKS:-1 2}; do
  ceiling=$(ceiling "$ranks" double)
  out=$(mpirun "${flags[@]}" -np "$ranks" "$bin" bench --cells "$cells" --fine-fraction "$fraction" \
          --steps "$steps" --repeat "$repeats")
  echo "$out" | grep -v '^mlups='
  mlups=$(echo "$out" | sed -n 's/^mlups=//p')
  awk -v r="$ranks" -v m="$mlups" -v c="$ceiling" 'BEGIN {
    printf "ranks=%d two-level mlups=%.1f ceiling=%.1f fraction=%.2f\n", r, m, c, m / c }'
done
