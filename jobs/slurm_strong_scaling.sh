#!/usr/bin/env bash
# Strong scaling measured on a cluster: one problem over 1, 2, 4, ... ranks up to the job's
# tasks, printed as the measured columns of jobs/scaling_model.py's table (docs/performance.md).
# Default: `winglbm bench` of the two-level grid (the paper's at L = 40: --cells 480, block
# 0.25); with CONFIG, a short run of that input with --profile, which also gives the halo
# exchange's share of the step (the model's comm %).
#
#   sbatch --ntasks=N jobs/slurm_strong_scaling.sh [CELLS] [FINE_FRACTION] [STEPS] [REPEATS]
#   CONFIG=inputs/revolving_re1000_a45.toml PERIODS=0.01 sbatch --ntasks=N jobs/slurm_strong_scaling.sh
#
# WINGLBM_BINARY (default build/winglbm) names the executable, WINGLBM_LAUNCHER (default srun)
# the launcher, which gets --ntasks=N.
#SBATCH --job-name=winglbm-strong
#SBATCH --exclusive
#SBATCH --time=02:00:00
#SBATCH --output=winglbm-strong-%j.out
set -euo pipefail
root=${WINGLBM_ROOT:-$(cd "$(dirname "$0")/.." && pwd)}
args=(strong --cells "${1:-480}" --fine-fraction "${2:-0.25}" --steps "${3:-10}"
      --repeat "${4:-3}")
if [ -n "${CONFIG:-}" ]; then
  args+=(--config "$CONFIG" --periods "${PERIODS:-0.01}" --out "${OUT:-scaling_strong}")
fi
exec python3 "$root/jobs/scaling_measure.py" "${args[@]}"
