# Sourced by the local benchmark scripts (jobs/bench_*.sh) after they set `root` (the
# repository): the binaries, mpirun's flags and the memory-bandwidth ceiling, alike in all.
#   WINGLBM  the binary to time (default: build/winglbm of this checkout)
#   BEFORE   another binary (e.g. an older commit's build), timed in turn with it where a
#            script supports it: `bins` holds both, BEFORE first
#   ROOFLINE the ceiling tool (default: ../shared/tools/roofline beside the checkout)
bin=${WINGLBM:-$root/build/winglbm}
bins=("$bin")
if [ -n "${BEFORE:-}" ]; then bins=("$BEFORE" "$bin"); fi
roofline=${ROOFLINE:-$root/../shared/tools/roofline}
# One rank per core; mpirun refuses root without the second flag.
flags=(--bind-to core)
if [ "$(id -u)" -eq 0 ]; then flags+=(--allow-run-as-root); fi

# ceiling RANKS PRECISION: the D3Q15 ceiling in MLUPS that roofline measures now.
ceiling() {
  "$roofline" "$1" 2>/dev/null | sed -n "s/.*d3q15_ceiling_MLUPS_$2=\([0-9.]*\).*/\1/p"
}

# ratio MLUPS CEILING_BEFORE CEILING_AFTER: "ceiling=A..B fraction=lo..hi", the figure against
# the ceilings measured right before and right after it (a shared host's bandwidth moves).
ratio() {
  awk -v m="$1" -v a="$2" -v b="$3" 'BEGIN {
    hi = (a > b) ? a : b; lo = (a > b) ? b : a
    printf "ceiling=%.1f..%.1f fraction=%.2f..%.2f", a, b, m / hi, m / lo }'
}
