#!/usr/bin/env bash
# Weak scaling measured on a cluster: `winglbm bench` of the two-level grid with the domain
# side grown as CELLS x ranks^(1/3) (each rank keeps its nodes) over 1, 2, 4, ... ranks up to
# the job's tasks, printed as the measured columns of jobs/scaling_model.py's table.
#
#   sbatch --ntasks=N jobs/slurm_weak_scaling.sh [CELLS] [FINE_FRACTION] [STEPS] [REPEATS]
#
# CELLS (default 192) is the side on one rank; WINGLBM_BINARY (default build/winglbm) names the
# executable, WINGLBM_LAUNCHER (default srun) the launcher, which gets --ntasks=N.
#SBATCH --job-name=winglbm-weak
#SBATCH --exclusive
#SBATCH --time=02:00:00
#SBATCH --output=winglbm-weak-%j.out
set -euo pipefail
root=${WINGLBM_ROOT:-$(cd "$(dirname "$0")/.." && pwd)}
exec python3 "$root/jobs/scaling_measure.py" weak --cells "${1:-192}" --fine-fraction "${2:-0.25}" \
  --steps "${3:-10}" --repeat "${4:-3}"
