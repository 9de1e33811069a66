# Sourced by the end-to-end test scripts (free_flight.sh, restart.sh), which take the same
# arguments: WINGLBM_BINARY INPUT WORKDIR TEST. Sets bin, input, work, test and defines
# winglbm_run NP ARGS...: `winglbm run INPUT ARGS...` on NP ranks with the harness's mpirun
# flags (root, more ranks than cores, no binding).
bin=$1
input=$2
work=$3
test=$4
winglbm_run() {
  local np=$1
  shift
  mpirun --allow-run-as-root --oversubscribe --bind-to none -np "$np" "$bin" run "$input" "$@"
}
