#!/usr/bin/env bash
# One winglbm run on a Slurm cluster that outlives the batch time limit: Slurm sends SIGUSR1
# to every task 5 minutes before the limit, winglbm writes a checkpoint and exits 0, and the
# job resubmits itself to continue from the newest checkpoint until the run is complete.
#
#   sbatch --ntasks=64 --time=24:00:00 jobs/slurm_run.sh inputs/revolving_re1000_a45.toml
#
# Size --ntasks, --mem-per-cpu and --time from `winglbm check CONFIG --ranks N`, which
# prints the memory per rank and the lattice updates per step (time per step ~ updates /
# (ranks x per-rank MLUPS of `winglbm bench`)); `jobs/slurm_sizing.py CONFIG` prints them.
# A resubmission by `sbatch "$0"` keeps only the #SBATCH lines, not command-line options:
# `jobs/slurm_sizing.py CONFIG --write job.sh` (one run) and `jobs/sweep.py slurm` (sweeps)
# write scripts with the resources as #SBATCH lines that set WINGLBM_RESUBMIT, the command
# that resubmits them, and run this script.
#SBATCH --job-name=winglbm
#SBATCH --signal=USR1@300
#SBATCH --requeue
#SBATCH --output=winglbm-%j.out
set -euo pipefail
config=${1:?usage: sbatch jobs/slurm_run.sh CONFIG.toml [--set key=value ...]}
shift
root=${WINGLBM_ROOT:-$(cd "$(dirname "$0")/.." && pwd)}
bin=${WINGLBM_BINARY:-$root/build/winglbm}  # slurm_sizing.py --binary sets it
dir=$("$bin" check "$config" "$@" | sed -n 's/^output dir *//p')
restart=()
if ls "$dir"/checkpoints/checkpoint_*.h5 >/dev/null 2>&1; then restart=(--restart latest); fi
srun "$bin" run "$config" "$@" "${restart[@]}"
# Done when summary.json says neither interrupted nor diverged; otherwise continue.
if grep -q '"interrupted": true' "$dir/summary.json"; then
  echo "winglbm: interrupted at the time limit; resubmitting to continue from the checkpoint"
  if [[ -n ${WINGLBM_RESUBMIT:-} ]]; then
    $WINGLBM_RESUBMIT
  else
    sbatch --dependency=singleton "$0" "$config" "$@"
  fi
fi
