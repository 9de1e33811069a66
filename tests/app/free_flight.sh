#!/usr/bin/env bash
# Free flight end to end (`winglbm run` with body.free = true), on a small flapping case whose
# body moves several coarse cells, so that the fine block shifts during the run:
#   restart   run 2N steps straight; run N, restart, run N more: forces.h5 (body state
#             included) and the final populations bitwise equal on the same rank count, with
#             block shifts before and after the restart; 1 -> 2 ranks equal to 1e-10.
#   translate the body translated at a prescribed constant velocity (body.velocity, 0.3 U_ref
#             along x, along y, and diagonally) with the block following, against a larger
#             static block covering the whole path (translation.py).
#   streaming in-place streaming (lattice.streaming = "aa") with block shifts: forces.h5 (body
#             state included) and the final populations bitwise those of two arrays, also
#             through a restart from an aa checkpoint written at an odd coarse step.
#   pair      the coarse steps paired (--pair always) against one at a time (--no-pair), with
#             block shifts: forces.h5 (body state included) and the final populations bitwise
#             equal (no shift fell within a pair: the log says none came late), and the
#             paired run did pair.
#   wall      a body started next to the floor falls until the block would reach the wall:
#             exit status 1, the reason on stderr and in summary.json, a checkpoint written.
# Usage: free_flight.sh WINGLBM_BINARY INPUT WORKDIR TEST
set -euo pipefail
source "$(dirname "$0")/case_args.sh" "$@"
run() {  # run NP ARGS...
  local np=$1
  shift
  winglbm_run "$np" \
    --set grid.L_cells=8 --set grid.fine_L=4 --set time.period_steps=400 --set flow.Re=200 \
    --set body.Fr=0.6 --set grid.height_L=6 --set output.fields_every_periods=0 --set output.checkpoint_every_steps=0 \
    --set output.progress_seconds=1000 --set lattice.collision=bgk "$@"
}
here=$(cd "$(dirname "$0")" && pwd)
compare=$here/compare_runs.py
rm -rf "$work"
mkdir -p "$work"
cd "$work"
shifts() { sed -n 's/.*followed the body: \([0-9]*\) shifts.*/\1/p' "$1"; }
case $test in
pair)
  run 2 --out single --set time.periods=0.6 --no-pair >single.log
  run 2 --out paired --set time.periods=0.6 --pair always >paired.log
  grep "followed the body" single.log paired.log
  [ "$(shifts paired.log)" -ge 2 ] || { echo "expected block shifts"; exit 1; }
  if grep -q "one coarse step late" paired.log; then echo "a shift fell within a pair"; exit 1; fi
  /usr/bin/python3 -c "import json, sys; n = json.load(open('paired/summary.json'))['coarse_steps_paired']; print('paired coarse steps', n); sys.exit(0 if n > 0 else 1)"
  /usr/bin/python3 "$compare" single paired 0
  ;;
restart)
  # 240 = 120 + 120 fine steps (T = 400).
  run 2 --out straight --set time.periods=0.6 >straight.log
  run 2 --out split --set time.periods=0.3 >first.log
  run 2 --out split --set time.periods=0.6 --restart latest >second.log
  cat straight.log first.log second.log | grep "followed the body"
  [ "$(shifts first.log)" -ge 1 ] && [ "$(shifts second.log)" -ge 1 ] ||
    { echo "expected block shifts on both sides of the restart"; exit 1; }
  /usr/bin/python3 "$compare" straight split 0
  run 1 --out one --set time.periods=0.3 >/dev/null
  run 2 --out one --set time.periods=0.6 --restart latest >/dev/null
  /usr/bin/python3 "$compare" straight one 1e-10
  ;;
streaming)
  # 240 fine steps; the split run stops after 61 coarse steps (122 fine steps).
  aa=(--set 'lattice.streaming="aa"')
  run 2 --out two --set 'lattice.streaming="two_array"' --set time.periods=0.6 >two.log
  run 2 --out aa "${aa[@]}" --set time.periods=0.6 >aa.log
  grep "followed the body" two.log aa.log
  [ "$(shifts aa.log)" -ge 1 ] || { echo "expected block shifts"; exit 1; }
  /usr/bin/python3 "$compare" two aa 0
  run 2 --out aa_split "${aa[@]}" --set time.periods=0.305 >first.log
  run 2 --out aa_split "${aa[@]}" --set time.periods=0.6 --restart latest >second.log
  ls aa_split/checkpoints/checkpoint_122.h5
  /usr/bin/python3 "$compare" two aa_split 0
  ;;
translate)
  for v in "0.3,0,0" "0,0.3,0" "0.2,0.2,0.2"; do
    common=(--set body.free=false --set "body.velocity=[$v]" --set time.periods=1)
    run 2 --out "follow_$v" "${common[@]}" >/dev/null
    run 2 --out "static_$v" "${common[@]}" --set grid.fine_L=5 --set grid.follow_body=false \
      >/dev/null
    echo "velocity [$v] U_ref:"
    # The following block of the run above: 32 cells from (32, 32, 32) (L = 8, W = 96).
    /usr/bin/python3 "$here/translation.py" "follow_$v" "static_$v" 32 32 32 32
  done
  ;;
wall)
  # Fine block 32 cells from y = 2 (one coarse cell above the floor): no room to follow down.
  status=0
  run 2 --out wall --set grid.height_L=2.25 --set time.periods=1 --set body.Fr=0.3 >log 2>&1 ||
    status=$?
  cat log
  [ "$status" -eq 1 ] || { echo "exit status $status, expected 1"; exit 1; }
  grep -q "would reach a wall" log || { echo "no message naming the wall"; exit 1; }
  ls wall/checkpoints/checkpoint_*.h5 >/dev/null || { echo "no checkpoint written"; exit 1; }
  /usr/bin/python3 - <<'PY'
import json
s = json.load(open("wall/summary.json"))
assert s["stopped"] and "wall" in s["stopped"], s["stopped"]
assert 0 < s["steps"] < 400, s["steps"]
print("summary: stopped at step", s["steps"])
PY
  ;;
*)
  echo "unknown test $test"
  exit 2
  ;;
esac
echo "free flight $test: ok"
