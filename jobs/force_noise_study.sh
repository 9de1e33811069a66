#!/usr/bin/env bash
# Issue 13 part 1: where the noise of the force histories comes from, and its remedy.
# The default case (revolving wing, alpha_r = 45 deg, Re_r = 100) at L = 12 (T = 1800, 4 periods)
# with one change at a time against BGK, and at L = 20 (T = 3000, 3 periods, the issue's target:
# C_L of the third period low-pass filtered at 20/T differs from the unfiltered by < 3 % of its
# rms, period means within 1 % of BGK's). Prints postprocess.force_noise for each run.
#   bgk         the paper's BGK
#   T2          twice T at the same Re: half the Mach number and half the lattice viscosity
#   D6          the fine block twice as large (D = 6 L): moves the fine/coarse interface
#   mrt10       D3Q15 MRT, bulk viscosity 10 x BGK's (ghost and flux moments at fixed rates)
#   bgk_bulk10  BGK with only its bulk viscosity raised 10 x (collision = "bgk_bulk")
#   mrt30       MRT, bulk viscosity 30 x (L = 20 only: the remedy that meets the target)
#   bgk_bulk30  BGK with its bulk viscosity 30 x (diverged at step 412)
# L40 (not in `all`): the paper's resolution (T = 6000, L40_PERIODS periods, default 2), BGK
# against MRT 30 x, and the two C_L/C_P histories drawn into OUT/L40_histories.png: 4 GiB,
# about 6 minutes per period on 2 quiet ranks (RANKS=2), 30 on one.
# Results of 2026-12-16: docs/force-noise.md. About 30 minutes on one core (RANKS=1).
# Usage: jobs/force_noise_study.sh [OUT] [L12|L20|L40|all]   (default output/force_noise_study all)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/output/force_noise_study}
which=${2:-all}
flags=(--oversubscribe)
[ "$(id -u)" -eq 0 ] && flags+=(--allow-run-as-root)
export OMPI_MCA_mpi_yield_when_idle=1
input=$root/inputs/default_revolving_re100_a45.toml
common=(--set output.fields_every_periods=0.0 --set output.checkpoint_every_steps=100000
        --set output.progress_seconds=60)
run_case() {  # name, L, T, periods, extra --set pairs...
  local name=$1 L=$2 T=$3 periods=$4
  shift 4
  local dir=$out/L${L}_$name
  if [ ! -f "$dir/summary.json" ]; then
    mpirun "${flags[@]}" -np "${RANKS:-1}" "${WINGLBM_BIN:-$root/build/winglbm}" run "$input" \
      --out "$dir" "${common[@]}" --set grid.L_cells=$L --set time.period_steps=$T \
      --set time.periods=$periods "$@" > "$dir.log" 2>&1
  fi
  PYTHONPATH=$root /usr/bin/python3 -m postprocess.force_noise "$dir/forces.h5" --period "${periods%.*}"
}
mkdir -p "$out"
if [ "$which" = L12 ] || [ "$which" = all ]; then
  run_case bgk 12 1800 4
  run_case T2 12 3600 4
  run_case D6 12 1800 4 --set grid.fine_L=6
  run_case mrt10 12 1800 4 --set 'lattice.collision="mrt"'
  run_case bgk_bulk10 12 1800 4 --set 'lattice.collision="bgk_bulk"'
fi
if [ "$which" = L20 ] || [ "$which" = all ]; then
  run_case bgk 20 3000 3
  run_case mrt10 20 3000 3 --set 'lattice.collision="mrt"'
  run_case mrt30 20 3000 3 --set 'lattice.collision="mrt"' --set lattice.bulk_viscosity_ratio=30
  run_case bgk_bulk10 20 3000 3 --set 'lattice.collision="bgk_bulk"'
  run_case bgk_bulk30 20 3000 3 --set 'lattice.collision="bgk_bulk"' \
    --set lattice.bulk_viscosity_ratio=30
fi
if [ "$which" = L40 ]; then
  periods=${L40_PERIODS:-2}
  run_case bgk 40 6000 "$periods"
  run_case mrt30 40 6000 "$periods" --set 'lattice.collision="mrt"' --set lattice.bulk_viscosity_ratio=30
  PYTHONPATH=$root /usr/bin/python3 -m postprocess.plot_history --from 0.05 --to "$periods" \
    -o "$out/L40_histories.png" \
    "$out/L40_bgk/forces.h5" "$out/L40_mrt30/forces.h5"
fi
