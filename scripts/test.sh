#!/usr/bin/env bash
# Quick start 2/2: set-up (packages, Release build in build/), then the whole
# test suite through ctest. Its exit status is the suite's.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cd "$root/build"
# ctest runs one test per core: each test's DEM loops on one thread (two
# multithreaded tests on the same cores would wait at every barrier); the
# thread tests set their own counts. The suite at 2 threads:
#   cd build && OMP_NUM_THREADS=2 ctest -j 1
OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}" ctest --output-on-failure -j "$(nproc)"
