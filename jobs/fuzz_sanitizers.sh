#!/usr/bin/env bash
# The whole malformed-input set of tests/cli/fuzz_inputs.py (every key of inputs/*.toml
# deleted, retyped, duplicated, misspelt; truncated, garbage, non-UTF-8, empty files; a
# directory; unknown sections; bad --set) against a winglbm built with AddressSanitizer and
# UndefinedBehaviorSanitizer, in its own build folder. Every case must exit 2 (or pass a
# valid input) naming the key or file, with no sanitizer report, signal, hang or file written.
# Usage: jobs/fuzz_sanitizers.sh [BUILD_DIR]   (default build-sanitizers; a first build takes
# a while on 2 cores, the cases some minutes)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-sanitizers}
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DWINGLBM_TESTS=OFF -DWINGLBM_NATIVE=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$build" --target winglbm --parallel "$(nproc)"
# Open MPI's own allocations are not winglbm's leaks; every other report fails the case.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:exitcode=99
export UBSAN_OPTIONS=print_stacktrace=1:exitcode=98
export OMPI_MCA_mpi_yield_when_idle=1
# The sanitizers slow start-up several-fold: 20 s per command instead of ctest's 5 s.
/usr/bin/python3 "$root/tests/cli/fuzz_inputs.py" "$build/winglbm" "$root/inputs" --timeout 20 --jobs 4
