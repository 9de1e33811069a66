#!/usr/bin/env bash
# Quick start 1: set up, build, and run the default case on 2 local ranks.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
cd "$root"
mpirun_flags=(-np 2)
[ "$(id -u)" -eq 0 ] && mpirun_flags+=(--allow-run-as-root)
[ "$(nproc)" -lt 2 ] && mpirun_flags+=(--oversubscribe)
exec mpirun "${mpirun_flags[@]}" build/winglbm run inputs/default_revolving_re100_a45.toml "$@"
