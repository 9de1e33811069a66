#!/usr/bin/env bash
# The revolving wing's angle-of-attack sweep (paper figure 7) at reduced resolution on this
# machine: one run per alpha_r, JOBS runs side by side on one rank each.
# Usage: jobs/alpha_sweep_local.sh [RE] [PERIODS] [JOBS] [INPUT]   (defaults 100 2 2 default)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
re=${1:-100}
periods=${2:-2}
jobs=${3:-2}
input=${4:-$root/inputs/default_revolving_re100_a45.toml}
out=$root/output/alpha_sweep_re$re
mkdir -p "$out"
for alpha in 10 20 30 40 45 50 60 70 80; do
  echo "$alpha"
done | xargs -P "$jobs" -I{} sh -c "'$root/build/winglbm' run '$input' --set flow.Re=$re \
  --set revolving.alpha_deg={} --set time.periods=$periods --set output.fields_every_periods=0 \
  --set output.checkpoint_every_steps=0 --set output.progress_seconds=60 \
  --out '$out/alpha_{}' > '$out/alpha_{}.log' 2>&1"
printf "%8s %10s %10s %10s\n" alpha_deg CL CP CPL
for alpha in 10 20 30 40 45 50 60 70 80; do
  /usr/bin/python3 - "$out/alpha_$alpha/summary.json" "$alpha" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))["periods"][-1]
print(f"{sys.argv[2]:>8} {p['CL']:10.4f} {p['CP']:10.4f} {p['CPL']:10.4f}")
PY
done
