#!/usr/bin/env bash
# Quick start 2: set up, build (warnings as errors), and run the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
WINGLBM_WERROR=ON "$root/scripts/setup.sh"
cd "$root/build"
ctest --output-on-failure -j "$(nproc)" -LE validation "$@"
