#!/usr/bin/env bash
# Issue 15's figures in one run, each against the memory-bandwidth ceiling measured in the same
# run by ../shared/tools/roofline, taken right before and right after each figure (on a shared
# host the two differ: the fraction is printed for both, lowest first), with the machine's load:
#   1. the kernel (`bench --cells 160`): 1 and 2 ranks, double and float, two_array and aa;
#      1b. two in-place steps in one pass against two steps (`bench --pair --cells 240`, the
#      paper coarse level's boundaries), 2 ranks, double and float (a binary without it skips);
#   2. the two-level step of the paper's grid (`bench --cells 480 --fine-fraction 0.25`) on 2
#      ranks against one level of as many updates (bench prints both), stepped one step at a
#      time and with its coarse steps paired as `run --pair always` makes them (--pair; a binary without it
#      skips);
#   3. the whole paper-grid flapping run (inputs/flapping_re100_base.toml, L = 40, Re_f = 100,
#      IB, forces every step) for 1,000 fine steps on 2 ranks with --profile, then the same grid
#      with case.model = "none" (the kinetic-energy history instead of the forces); each also
#      without its final checkpoint's time (the time steps alone, from the profile);
#   4. the disk: `dd conv=fdatasync` of 1.8 GB, buffered and direct, beside the run's
#      checkpoint rate.
# Usage: jobs/bench_issue15.sh [OUT_DIR]      (WINGLBM=binary, STREAMINGS="two_array aa",
#        WHOLE_STREAMING: the storage of the whole runs, each binary's default if unset; BEFORE=another binary, e.g.
#        an older commit's build: every figure is then measured for it too, right before, with
#        the same ceiling, so the two are comparable)
# About 15 minutes on the 2-core development machine; run it with nothing else running. Where
# the host's bandwidth moves within seconds, jobs/bench_sampled.py gives the kernel and
# two-level figures as medians of many samples, each between two ceilings.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/output/bench_issue15}
source "$root/jobs/bench_common.sh"
streamings=${STREAMINGS:-two_array aa}
whole_streaming=${WHOLE_STREAMING:-}
mkdir -p "$out"
load() { cut -d' ' -f1 /proc/loadavg; }
for b in "${bins[@]}"; do echo "binary $b"; done
echo "source $(cd "$root" && git log --oneline -1 2>/dev/null | cut -c1-60)"
echo "load at start $(load)"

echo "## 1. kernel, bench --cells 160 (best of 5 repeats of 20 steps)"
for precision in double float; do
  for ranks in 1 2; do
    c=$(ceiling "$ranks" "$precision")
    for s in $streamings; do
      for b in "${bins[@]}"; do
        m=$(mpirun "${flags[@]}" -np "$ranks" "$b" bench --cells 160 --steps 20 --repeat 5 \
              --precision "$precision" --streaming "$s" | sed -n 's/^mlups=//p')
        c2=$(ceiling "$ranks" "$precision")
        echo "kernel $precision ranks=$ranks $s mlups=$m $(ratio "$m" "$c" "$c2") load=$(load) ($b)"
        c=$c2
      done
    done
  done
done

echo "## 1b. two in-place steps in one pass (the coarse level's pairs), bench --pair --cells 240, 2 ranks"
for precision in double float; do
  c=$(ceiling 2 "$precision")
  for b in "${bins[@]}"; do
    if ! "$b" bench --help | grep -q -- --pair; then continue; fi
    mpirun "${flags[@]}" -np 2 "$b" bench --pair --cells 240 --steps 16 --repeat 5 \
      --precision "$precision" >"$out/pair_$precision.txt"
    grep '^bench: pair:' "$out/pair_$precision.txt"
    m=$(sed -n 's/^mlups=//p' "$out/pair_$precision.txt")
    c2=$(ceiling 2 "$precision")
    echo "pair $precision ranks=2 mlups=$m $(ratio "$m" "$c" "$c2") load=$(load) ($b)"
    c=$c2
  done
done

echo "## 2. two-level step, bench --cells 480 --fine-fraction 0.25, 2 ranks"
c=$(ceiling 2 double)
for b in "${bins[@]}"; do
  echo "($b)"
  mpirun "${flags[@]}" -np 2 "$b" bench --cells 480 --fine-fraction 0.25 --steps 5 --repeat 3 \
    | tee "$out/two_level.txt" | grep -v '^mlups='
  m=$(sed -n 's/^mlups=//p' "$out/two_level.txt")
  c2=$(ceiling 2 double)
  echo "two-level ranks=2 mlups=$m $(ratio "$m" "$c" "$c2") load=$(load)"
  c=$c2
  if ! "$b" bench --help | grep -q -- "with --fine-fraction, the two-level step"; then continue; fi
  mpirun "${flags[@]}" -np 2 "$b" bench --cells 480 --fine-fraction 0.25 --steps 6 --repeat 3 \
    --pair | tee "$out/two_level_paired.txt" | grep -E 'vs one level|coupling'
  m=$(sed -n 's/^mlups=//p' "$out/two_level_paired.txt")
  c2=$(ceiling 2 double)
  echo "two-level paired ranks=2 mlups=$m $(ratio "$m" "$c" "$c2") load=$(load)"
  c=$c2
done

echo "## 3. whole paper-grid flapping run, 1,000 fine steps, 2 ranks, --profile"
c=$(ceiling 2 double)
for model in flapping none; do
 for b in "${bins[@]}"; do
  dir="$out/whole_$model"
  rm -rf "$dir"
  echo "($b, model $model)"
  extra=()
  [ -n "$whole_streaming" ] && extra=(--set "lattice.streaming=\"$whole_streaming\"")
  mpirun "${flags[@]}" -np 2 "$b" run "$root/inputs/flapping_re100_base.toml" --out "$dir" \
    --set time.periods=0.16666667 --set output.fields_every_periods=0 \
    --set output.checkpoint_every_steps=0 --set "case.model=\"$model\"" \
    "${extra[@]}" --profile > "$dir.log" 2>&1 || true
  grep -E "finished|DIVERGED|error" "$dir.log" | tail -2
  sed -n '/phase  /,/field files:/p' "$dir.log" | grep -v "^ *$"
  # The run's rate over its whole profiled time, the final checkpoint included (at the end of a
  # run there is no sweep to hide it behind), and the same without the output's time. summary's
  # mlups is the time loop's rate (over wall_seconds, which ends before the final checkpoint):
  # times wall_seconds it gives the updates.
  read -r m ms < <(/usr/bin/python3 -c "import json; s = json.load(open('$dir/summary.json'))
p = s['profile']; t = p['total_seconds']; u = s['mlups'] * s['wall_seconds']
print(u / t, u / (t - p['phases']['checkpoints'] - p['phases']['field_files']))")
  c2=$(ceiling 2 double)
  echo "whole run model=$model ranks=2 mlups=$m $(ratio "$m" "$c" "$c2") load=$(load)"
  echo "whole run model=$model ranks=2, time steps alone: mlups=$ms $(ratio "$ms" "$c" "$c2")"
  c=$c2
 done
done

echo "## 4. disk: through the page cache, and past it (O_DIRECT, as the checkpoints write)"
dd if=/dev/zero of="$out/dd.bin" bs=16M count=112 conv=fdatasync 2>&1 | tail -1
rm -f "$out/dd.bin"
dd if=/dev/zero of="$out/dd.bin" bs=16M count=112 oflag=direct conv=fdatasync 2>&1 | tail -1
rm -f "$out/dd.bin"
echo "load at end $(load)"
