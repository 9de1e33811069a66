#!/usr/bin/env bash
# Restart tests of `winglbm run` (issue 5), on a small revolving-wing case:
#   equivalence  run 2N steps straight; run N, stop (checkpoint), restart, run N more: forces.h5
#                and the final populations must be bitwise equal on the same rank count, and
#                equal to 1e-12 when the restart uses another rank count (2 -> 1, 1 -> 2).
#   sigterm      SIGTERM to one rank mid-run: exit status 0, a checkpoint, and a restart that
#                continues the force series without a gap or a duplicate.
#   abort        a checkpoint write interrupted (test hook) leaves the previous checkpoint,
#                which still restarts.
#   streaming    in-place streaming (lattice.streaming = "aa") on one uniform level: forces.h5
#                and the final populations bitwise those of two arrays, on 1 and 2 ranks, also
#                after a restart from a checkpoint written at an odd step (the swapped storage).
#   energy       no wings (case.model = "none"), two levels: history.h5's kinetic energy, taken
#                by the sweeps (its row one step late) and at a checkpoint by a pass of its own,
#                bitwise the same straight and through restarts at a row's step and between rows.
#   streaming_two_level  the same on the default two-level grid (coarse level + fine block):
#                forces.h5 and the final populations of both levels bitwise those of two
#                arrays, on 2 and 1 ranks, also after a restart from a checkpoint written at
#                an odd coarse step (the coarse level swapped) and from a two_array checkpoint.
#   pair         two coarse steps per pass over memory away from the block (--pair always)
#                against one at a time (--no-pair): forces.h5 and the final populations
#                bitwise equal, on 2 and 1 ranks, and with checkpoints every 7 fine steps
#                (boundaries where no pair may straddle) and a restart from one of them; the
#                default, --pair auto (both in turn, then the faster), likewise.
#   mismatch     a restart from another configuration, a missing or a corrupt file: exit
#                status 2 and a message naming the key or the file.
# Usage: restart.sh WINGLBM_BINARY INPUT WORKDIR TEST
set -euo pipefail
source "$(dirname "$0")/case_args.sh" "$@"
run() {  # run NP ARGS...
  local np=$1
  shift
  winglbm_run "$np" \
    --set grid.L_cells=8 --set time.period_steps=600 --set output.fields_every_periods=0 \
    --set output.checkpoint_every_steps=0 --set output.progress_seconds=1000 "$@"
}
here=$(cd "$(dirname "$0")" && pwd)
compare=$here/compare_runs.py
rm -rf "$work"
mkdir -p "$work"
cd "$work"
case $test in
equivalence)
  # 200 and 100 fine steps: periods 1/3 and 1/6 of T = 600.
  run 2 --out straight --set time.periods=0.33333333
  run 2 --out split --set time.periods=0.16666667
  run 2 --out split --set time.periods=0.33333333 --restart latest
  /usr/bin/python3 "$compare" straight split 0
  run 2 --out split_ranks --set time.periods=0.16666667
  run 1 --out split_ranks --set time.periods=0.33333333 --restart latest
  /usr/bin/python3 "$compare" straight split_ranks 1e-12
  run 1 --out straight_one --set time.periods=0.33333333
  run 1 --out one_to_two --set time.periods=0.16666667
  run 2 --out one_to_two --set time.periods=0.33333333 --restart latest
  /usr/bin/python3 "$compare" straight_one one_to_two 1e-12
  ;;
sigterm)
  # Four periods (2400 steps, seconds on a quiet machine): long enough that the signal, sent
  # at the first progress line (0.2 s), arrives mid-run however fast the machine (0.5 periods
  # finished in 0.36 s on a quiet one, before the signal).
  run 2 --out straight --set time.periods=4 >/dev/null
  run 2 --out killed --set time.periods=4 --set output.progress_seconds=0.2 >log 2>&1 &
  launcher=$!
  # Wait until the run is stepping, then signal one rank only.
  for _ in $(seq 100); do grep -q "^step" log 2>/dev/null && break; sleep 0.2; done
  pid=$(pgrep -f "^$bin run $input" | head -n 1)  # a rank, not mpirun
  kill -TERM "$pid"
  status=0
  wait "$launcher" || status=$?
  cat log
  [ "$status" -eq 0 ] || { echo "exit status $status after SIGTERM, expected 0"; exit 1; }
  grep -q "interrupted by a signal" log || { echo "the run did not stop on the signal"; exit 1; }
  ls killed/checkpoints/checkpoint_*.h5
  run 2 --out killed --set time.periods=4 --restart latest >/dev/null
  /usr/bin/python3 "$compare" straight killed 0
  ;;
abort)
  run 2 --out aborted --set time.periods=0.1
  first=$(ls aborted/checkpoints/)
  status=0
  WINGLBM_TEST_ABORT_CHECKPOINT=1 run 2 --out aborted \
    --set time.periods=0.2 --restart latest >log 2>&1 || status=$?
  [ "$status" -ne 0 ] || { echo "the interrupted write should have failed the run"; exit 1; }
  ls aborted/checkpoints/
  [ "$(ls aborted/checkpoints/ | grep -c '\.tmp$')" -eq 1 ] || { echo "no partial file left"; exit 1; }
  run 2 --out aborted --set time.periods=0.2 --restart latest | grep "restarted from.*$first"
  ;;
fields)
  # output.fields_at writes field files at the first steps reaching the given t/T, and each
  # XDMF names datasets of its file.
  run 2 --out fields --set time.periods=0.1 --set 'output.fields_at=[0.05, 0.0833]' >/dev/null
  ls fields/fields/fields_00000030.h5 fields/fields/fields_00000050.h5
  /usr/bin/python3 "$here/../io/check_xmf.py" fields/fields/*.xmf
  ;;
streaming)
  # 101 and 200 steps on a 64 x 65 x 65 level (the wing's IB and the walls included).
  uni=(--set grid.fine_L=0 --set grid.domain_L=8 --set grid.height_L=4)
  aa=(--set 'lattice.streaming="aa"')
  uni+=(--set 'lattice.streaming="two_array"')  # the reference; aa's setting comes after it
  run 2 --out two "${uni[@]}" --set time.periods=0.33333333
  run 2 --out aa "${uni[@]}" "${aa[@]}" --set time.periods=0.33333333
  /usr/bin/python3 "$compare" two aa 0
  run 1 --out aa_split "${uni[@]}" "${aa[@]}" --set time.periods=0.16833333
  run 1 --out aa_split "${uni[@]}" "${aa[@]}" --set time.periods=0.33333333 --restart latest
  run 1 --out two_one "${uni[@]}" --set time.periods=0.33333333
  /usr/bin/python3 "$compare" two_one aa_split 0
  run 2 --out two_to_aa "${uni[@]}" --set time.periods=0.16833333
  run 2 --out two_to_aa "${uni[@]}" "${aa[@]}" --set time.periods=0.33333333 --restart latest
  /usr/bin/python3 "$compare" two two_to_aa 0
  ;;
energy)
  # 200 steps, a row every 10 (forces_every_steps); restarts at step 100 (a row's) and 106.
  none=(--set 'case.model="none"' --set output.forces_every_steps=10)
  run 2 --out straight "${none[@]}" --set time.periods=0.33333333
  run 2 --out at_row "${none[@]}" --set time.periods=0.16666667
  run 2 --out at_row "${none[@]}" --set time.periods=0.33333333 --restart latest
  /usr/bin/python3 "$compare" straight at_row 0
  run 2 --out between "${none[@]}" --set time.periods=0.17666667
  run 2 --out between "${none[@]}" --set time.periods=0.33333333 --restart latest
  /usr/bin/python3 "$compare" straight between 0
  ;;
streaming_two_level)
  # 200 coarse steps (400 fine steps); the split runs stop after 101 coarse steps (202 fine).
  aa=(--set 'lattice.streaming="aa"')
  two=(--set 'lattice.streaming="two_array"')
  run 2 --out two "${two[@]}" --set time.periods=0.66666667
  run 2 --out aa "${aa[@]}" --set time.periods=0.66666667
  /usr/bin/python3 "$compare" two aa 0
  run 1 --out aa_split "${aa[@]}" --set time.periods=0.33666667
  run 1 --out aa_split "${aa[@]}" --set time.periods=0.66666667 --restart latest
  run 1 --out two_one "${two[@]}" --set time.periods=0.66666667
  /usr/bin/python3 "$compare" two_one aa_split 0
  run 2 --out two_to_aa "${two[@]}" --set time.periods=0.33666667
  run 2 --out two_to_aa "${aa[@]}" --set time.periods=0.66666667 --restart latest
  /usr/bin/python3 "$compare" two two_to_aa 0
  ;;
pair)
  for np in 2 1; do
    run $np --out single_$np --set time.periods=0.16666667 --no-pair
    run $np --out paired_$np --set time.periods=0.16666667 --pair always
    /usr/bin/python3 "$compare" single_$np paired_$np 0
    # the paired run did pair (50 coarse steps, all of them), the other none
    grep -q '"coarse_steps_paired": 50,' paired_$np/summary.json
    grep -q '"coarse_steps_paired": 0,' single_$np/summary.json
  done
  # --pair auto (the default) mixes both modes (a trial of 8 units, 4 paired, then the faster
  # one): the same results; its trial is in summary.json.
  run 2 --out auto --set time.periods=0.16666667
  /usr/bin/python3 "$compare" single_2 auto 0
  grep -q '"pair_mode": "auto",' auto/summary.json
  grep -q '"pair_trials": [1-9]' auto/summary.json
  n=$(sed -n 's/.*"coarse_steps_paired": \([0-9]*\),.*/\1/p' auto/summary.json)
  [ "$n" -ge 8 ] || { echo "auto paired $n coarse steps, expected its trial's 8 or more"; exit 1; }
  run 2 --out ticked --set time.periods=0.08333333 --set output.checkpoint_every_steps=7
  run 2 --out ticked --set time.periods=0.16666667 --set output.checkpoint_every_steps=7 \
    --restart latest
  /usr/bin/python3 "$compare" single_2 ticked 0
  ;;
mismatch)
  # A checkpoint of another configuration is refused, naming the key; so are a missing and a
  # corrupt file.
  run 1 --out first --set time.periods=0.05 >/dev/null
  expect_refusal() {  # expect_refusal PATTERN ARGS...
    local pattern=$1
    shift
    local status=0
    run 1 "$@" >log 2>&1 || status=$?
    cat log
    [ "$status" -eq 2 ] || { echo "exit status $status, expected 2"; exit 1; }
    grep -q -- "$pattern" log || { echo "the message does not name '$pattern'"; exit 1; }
  }
  expect_refusal "flow.Re" --out first --set flow.Re=200 --set time.periods=0.1 --restart latest
  expect_refusal "--restart nowhere.h5" --out first --restart nowhere.h5
  echo "not hdf5" >corrupt.h5
  expect_refusal "not a readable winglbm checkpoint" --out first --restart corrupt.h5
  expect_refusal "no complete checkpoint" --out empty --restart latest
  ;;
*)
  echo "unknown test $test"
  exit 2
  ;;
esac
echo "$test: ok"
