#!/usr/bin/env bash
# A freely falling sphere's terminal velocity against the standard drag curve (Clift, Grace &
# Weber 1978; Schiller-Naumann printed beside) at terminal Re 20 and 100, within 5 %: the
# free-flight verification (the ctest `validation` case validation_falling_sphere runs this).
# Each case is inputs/falling_sphere_re<Re>.toml run to its end (resumed from its newest
# checkpoint if one is there), then postprocess.falling_sphere on its forces.h5.
# Usage: jobs/validate_falling_sphere.sh [OUT] [Re...]   (defaults output/validate_falling_sphere, 20 100;
#        RANKS=2; about 10 minutes per case on 2 cores)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/output/validate_falling_sphere}
shift || true
cases=("$@")
[ ${#cases[@]} -eq 0 ] && cases=(20 100)
flags=(--oversubscribe)
[ "$(id -u)" -eq 0 ] && flags+=(--allow-run-as-root)
export OMPI_MCA_mpi_yield_when_idle=1
status=0
for re in "${cases[@]}"; do
  dir=$out/re$re
  restart=()
  ls "$dir"/checkpoints/checkpoint_*.h5 > /dev/null 2>&1 && restart=(--restart latest)
  mpirun "${flags[@]}" -np "${RANKS:-2}" "${WINGLBM_BIN:-$root/build/winglbm}" run \
    "$root/inputs/falling_sphere_re$re.toml" --out "$dir" "${restart[@]}" \
    --set output.progress_seconds=60
  PYTHONPATH=$root /usr/bin/python3 -m postprocess.falling_sphere "$dir/forces.h5" || status=1
done
exit $status
