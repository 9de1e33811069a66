#!/usr/bin/env bash
# Issue 3's multi-block overhead on a quiet, whole cluster node: the two-level step against its
# levels uncoupled and against one uniform level of as many updates, with the roofline ceiling
# measured in the same job, on 1, 2, 4, ... ranks (jobs/bench_two_level.sh). A shared machine
# cannot tell 5 % from 30 % (repeats of the same binary spread by that much on the 2-core
# development machine); this is the measurement the 15 % target needs.
#
#   sbatch jobs/slurm_bench_two_level.sh [CELLS] [FINE_FRACTION]     (defaults 480 0.25)
#
# 480 is the paper's grid at L = 40 (coarse 240^3, fine block 121^3); 960 (L = 80) needs ~70 GB.
#SBATCH --job-name=winglbm-bench2
#SBATCH --nodes=1
#SBATCH --exclusive
#SBATCH --time=01:00:00
#SBATCH --output=winglbm-bench2-%j.out
set -euo pipefail
root=${WINGLBM_ROOT:-$(cd "$(dirname "$0")/.." && pwd)}
cores=${SLURM_CPUS_ON_NODE:-$(nproc)}
ranks="1"
r=2
while [ "$r" -le "$cores" ]; do ranks="$ranks $r"; r=$((r * 2)); done
RANKS="$ranks" "$root/jobs/bench_two_level.sh" "${1:-480}" "${2:-0.25}" 5 7
