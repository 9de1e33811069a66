#!/usr/bin/env bash
# What a long run on a cluster meets, on a small revolving-wing case (L = 8, T = 300) on 2 ranks:
#   period_means     stopped in mid-period and continued (same and another rank count): every
#                    period of summary.json equals the straight run's (1e-12) and the means that
#                    postprocess/coefficients.py computes from forces.h5.
#   kill_midrun      SIGKILL to one rank mid-run (ten periods): --restart latest continues,
#                    forces.h5 and the final populations bitwise equal to a straight run's.
#   kill_checkpoint  one rank SIGKILLed in the middle of a checkpoint write (test hook): the
#                    half-written file is never picked, the continued run equals a straight one.
#   full_checkpoint  a checkpoint write fails on one rank as on a full disk (test hook): one
#   full_fields      message naming the file and the error, exit status 3 within the timeout,
#                    no partial file, the previous checkpoint unchanged and restartable; the
#                    same for a field file.
#   full_tmpfs       the same with a real full disk (a small tmpfs; skipped where mount fails).
#   diverge          a non-finite population (test hook): the run stops at the next check
#                    naming level, node and step, exit status 1, summary.json says diverged,
#                    no checkpoint of the diverged state, the last good one kept.
#   mach             a local Mach number above 0.3 is warned of once, naming where.
#   checkpoint_once  a run whose last step is a checkpoint step writes that checkpoint once.
#   corrupt          --restart of a truncated file, another format version, another case, a
#                    field file and a foreign HDF5 file: exit status 2 naming the file and why,
#                    nothing in the output folder changed.
# Usage: long_runs.sh WINGLBM_BINARY INPUT WORKDIR TEST
set -euo pipefail
bin=$1
input=$2
work=$3
test=$4
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
py=/usr/bin/python3
export PYTHONPATH=$repo  # compare_summaries.py imports the postprocess package
export OMPI_MCA_mpi_yield_when_idle=1
run() {  # run NP ARGS...
  local np=$1
  shift
  timeout 120 mpirun --allow-run-as-root --oversubscribe --bind-to none -np "$np" "$bin" run \
    "$input" --set grid.L_cells=8 --set time.period_steps=300 \
    --set output.fields_every_periods=0 --set output.checkpoint_every_steps=0 \
    --set output.progress_seconds=1000 "$@"
}
fail() {
  echo "FAIL: $*"
  exit 1
}
# expect_status WANT LOG ARGS...: runs, keeps the output in LOG, checks the exit status.
expect_status() {
  local want=$1 log=$2
  shift 2
  local status=0
  "$@" >"$log" 2>&1 || status=$?
  cat "$log"
  [ "$status" -eq "$want" ] || fail "exit status $status, expected $want"
}
# wait_released DIR: mpirun may return before every rank of a killed job is gone; a restart
# while the lock's process still lives is (rightly) refused.
wait_released() {
  local pid
  pid=$(sed -n 's/^pid=//p' "$1/run.lock" 2>/dev/null || true)
  [ -n "$pid" ] || return 0
  for _ in $(seq 100); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  fail "process $pid of the killed run still lives after 10 s"
}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
case $test in
period_means)
  # 600 fine steps straight; stopped at 150 (half of period 1) and continued.
  run 2 --out straight --set time.periods=2 >/dev/null
  run 2 --out split --set time.periods=0.5 >/dev/null
  cp -r split split_ranks
  run 2 --out split --set time.periods=2 --restart latest | tee log
  grep -q "restarted from .*checkpoint_150.h5" log || fail "not restarted at step 150"
  run 1 --out split_ranks --set time.periods=2 --restart latest >/dev/null
  $py "$here/compare_summaries.py" straight split straight/forces.h5 split/forces.h5
  $py "$here/compare_summaries.py" straight split_ranks split_ranks/forces.h5
  ;;
kill_midrun)
  # Ten periods (3000 steps) so that a loaded machine cannot finish the run between the first
  # checkpoint's appearance and the kill (with four, it sometimes did).
  opts=(--set time.periods=10 --set output.checkpoint_every_steps=100)
  run 2 --out straight "${opts[@]}" >/dev/null
  run 2 --out kill_midrun "${opts[@]}" >log 2>&1 &
  launcher=$!
  for _ in $(seq 300); do
    ls kill_midrun/checkpoints/checkpoint_*.h5 >/dev/null 2>&1 && break
    sleep 0.1
  done
  pid=$(pgrep -f "^$bin run $input .*--out kill_midrun" | tail -n 1) || {
    cat log
    fail "no rank running"
  }
  kill -KILL "$pid" || {
    cat log
    fail "rank $pid exited before the kill"
  }
  status=0
  wait "$launcher" || status=$?
  cat log
  [ "$status" -ne 0 ] || fail "the run finished before the kill (status 0)"
  grep -q "^finished" log && fail "the run finished before the kill"
  ls kill_midrun/checkpoints/
  wait_released kill_midrun
  run 2 --out kill_midrun "${opts[@]}" --restart latest | tee log
  grep -q "restarted from" log || fail "no restart"
  $py "$here/compare_runs.py" straight kill_midrun 0
  ;;
kill_checkpoint)
  opts=(--set time.periods=1 --set output.checkpoint_every_steps=100)
  run 2 --out straight "${opts[@]}" >/dev/null
  run 2 --out kill_cp --set time.periods=0.33333334 >/dev/null
  status=0
  WINGLBM_TEST_ABORT_CHECKPOINT=kill run 2 --out kill_cp "${opts[@]}" --restart latest \
    >log 2>&1 || status=$?
  cat log
  [ "$status" -ne 0 ] || fail "the killed write did not fail the run"
  ls kill_cp/checkpoints/
  [ -e kill_cp/checkpoints/checkpoint_200.h5.tmp ] || fail "no half-written checkpoint_200"
  [ -e kill_cp/checkpoints/checkpoint_200.h5 ] && fail "a half-written checkpoint_200.h5"
  wait_released kill_cp
  run 2 --out kill_cp "${opts[@]}" --restart latest | tee log
  grep -q "restarted from .*checkpoint_100.h5" log || fail "not restarted from checkpoint_100"
  $py "$here/compare_runs.py" straight kill_cp 0
  ;;
full_checkpoint | full_fields)
  run 2 --out full --set time.periods=0.33333334 >/dev/null
  sum=$(md5sum full/checkpoints/checkpoint_100.h5)
  if [ "$test" = full_checkpoint ]; then
    hook=checkpoint_ name=checkpoints/checkpoint_200.h5.tmp extra=()
  else
    hook=fields_ name=fields/fields_00000150.h5 extra=(--set 'output.fields_at=[0.5]')
  fi
  WINGLBM_TEST_FAIL_WRITE=$hook expect_status 3 log run 2 --out full --restart latest \
    --set time.periods=0.66666667 "${extra[@]}"
  grep -q "winglbm: error: cannot write .*$name.*No space left on device" log ||
    fail "no message naming $name and the error"
  # the other rank finds the partial file removed: it must not blame a missing file
  ! grep -q "No such file or directory" log || fail "a rank reports a missing file, not the cause"
  ls -R full
  [ -z "$(find full -name '*_200.h5*' -o -name 'fields_*.h5')" ] || fail "a partial file is left"
  [ "$(md5sum full/checkpoints/checkpoint_100.h5)" = "$sum" ] || fail "checkpoint_100 changed"
  wait_released full
  run 2 --out full --restart latest --set time.periods=0.66666667 | tee log
  grep -q "restarted from .*checkpoint_100.h5" log || fail "not restarted from checkpoint_100"
  ;;
full_tmpfs)
  # A checkpoint is 14 MiB here: a 24 MiB disk holds the first but not the second.
  mkdir disk
  mount -t tmpfs -o size=24m tmpfs disk 2>/dev/null || {
    echo "cannot mount a tmpfs here: skipped"
    exit 77
  }
  trap 'umount "$work/disk"' EXIT
  expect_status 3 log run 2 --out disk/run --set time.periods=1 \
    --set output.checkpoint_every_steps=100
  grep -q "winglbm: error: cannot write .*checkpoint_200.h5.tmp.*No space left on device" log ||
    fail "no message naming checkpoint_200.h5.tmp and the error"
  ! grep -q "No such file or directory" log || fail "a rank reports a missing file, not the cause"
  ls disk/run/checkpoints/
  [ "$(ls disk/run/checkpoints/)" = checkpoint_100.h5 ] || fail "not only checkpoint_100.h5 left"
  wait_released disk/run
  cp -r disk/run copy
  run 2 --out copy --restart latest --set time.periods=0.5 | tee log
  grep -q "restarted from .*checkpoint_100.h5" log || fail "not restarted from checkpoint_100"
  ;;
diverge)
  # Checked at every step (progress lines due at once): found where it was made, at step 150.
  WINGLBM_TEST_POISON=150:nan expect_status 1 log run 2 --out every --set time.periods=1 \
    --set output.checkpoint_every_steps=100 --set output.progress_seconds=1e-6
  grep -q "diverged: a non-finite population at step 150 (fine level, node (" log ||
    fail "the divergence is not reported at step 150 naming level and node"
  # Checked at checkpoints (and the force at every step) only: found by step 200 at the
  # latest, whose checkpoint is not written.
  WINGLBM_TEST_POISON=150:nan expect_status 1 log run 2 --out sparse --set time.periods=1 \
    --set output.checkpoint_every_steps=100
  at=$(sed -n 's/.*diverged: a non-finite population at step \([0-9]*\) (.*/\1/p' log)
  [ -n "$at" ] && [ "$at" -ge 150 ] && [ "$at" -le 200 ] || fail "not found in steps 150-200"
  [ "$(ls sparse/checkpoints/)" = checkpoint_100.h5 ] || fail "not only checkpoint_100.h5 kept"
  $py - <<'EOF'
import json
for d, first, last in (("every", 150, 150), ("sparse", 150, 200)):
    s = json.load(open(f"{d}/summary.json"))
    assert s["diverged"] is True and first <= s["diverged_at_step"] <= last, (d, s)
EOF
  run 2 --out sparse --set time.periods=0.5 --restart latest | grep "restarted from"
  ;;
mach)
  # T = 600: the wing itself stays below Mach 0.3 (at T = 300 its tip passes it).
  WINGLBM_TEST_POISON=120:fast run 2 --out mach --set time.periods=0.5 --set time.period_steps=600 \
    --set output.progress_seconds=1e-6 >log 2>&1 || true
  grep "warning: local Mach" log || true
  [ "$(grep -c "warning: local Mach number" log)" -eq 1 ] || fail "not warned exactly once"
  grep -q "warning: local Mach number 0\.5.* at step 120 (fine level, node (" log ||
    fail "the warning does not say where and when"
  ;;
checkpoint_once)
  run 1 --out once --set time.periods=0.33333334 --set output.checkpoint_every_steps=50 | tee log
  [ "$(grep -c "^checkpoint .*checkpoint_50.h5" log)" -eq 1 ] || fail "checkpoint_50 not once"
  [ "$(grep -c "^checkpoint .*checkpoint_100.h5" log)" -eq 1 ] || fail "checkpoint_100 not once"
  ;;
corrupt)
  run 1 --out good --set time.periods=0.05 >/dev/null
  run 1 --out other --set time.periods=0.05 --set flow.Re=200 >/dev/null
  cp=$(ls good/checkpoints/checkpoint_*.h5)
  head -c 100000 "$cp" >truncated.h5
  cp "$cp" version.h5
  run 1 --out fields --set time.periods=0.05 --set 'output.fields_at=[0.05]' >/dev/null
  $py - <<'EOF'
import h5py
with h5py.File("version.h5", "r+") as f:
    f.attrs["format_version"] = 1.0
with h5py.File("foreign.h5", "w") as f:
    f["data"] = [1.0, 2.0]
EOF
  before=$(find good -type f -exec md5sum {} + | sort)
  refuse() {  # refuse FILE PATTERN
    expect_status 2 log run 1 --out good --set time.periods=0.1 --restart "$1"
    grep -q -- "--restart $1.*$2" log || fail "the message does not name $1 and '$2'"
  }
  refuse truncated.h5 "truncated\|cannot open"
  refuse version.h5 "format version 1, this winglbm reads version 2"
  refuse "$(ls other/checkpoints/checkpoint_*.h5)" "flow.Re"
  refuse "$(ls fields/fields/fields_*.h5)" "a field file, not a checkpoint"
  refuse foreign.h5 "not written by winglbm"
  [ "$(find good -type f -exec md5sum {} + | sort)" = "$before" ] || fail "good/ was changed"
  ;;
*)
  echo "unknown test $test"
  exit 2
  ;;
esac
echo "$test: ok"
