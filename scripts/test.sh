#!/usr/bin/env bash
# Quick start 2/2: set-up (packages, Release build in build/), then the whole
# test suite through ctest. Its exit status is the suite's.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cd "$root/build"
ctest --output-on-failure -j "$(nproc)"
