#!/usr/bin/env bash
# Quick start 2: set up, build (warnings as errors), and run the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
WINGLBM_WERROR=ON "$root/scripts/setup.sh"
cd "$root/build"
# The tests assume no calibration (check's default rate) unless they write their own: a
# `bench --calibrate` of this machine in ~/.config must not change what they expect.
export WINGLBM_CALIBRATION="$root/build/tests-have-no-calibration.json"
ctest --output-on-failure -j "$(nproc)" -LE validation "$@"
