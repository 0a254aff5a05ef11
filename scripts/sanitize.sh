#!/bin/sh
# Builds the test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# (cmake -DROCKFILL_SANITIZE=ON) in build-sanitize/ and runs it; any
# sanitizer report fails the test that triggered it. Arguments are passed
# to ctest, e.g.  scripts/sanitize.sh -R '^(dem|cases)/'
# Leak checking is off: MPI and PETSc keep their allocations until exit.
# ROCKFILL_SANITIZE_TARGETS limits the build to some targets, e.g.
#   ROCKFILL_SANITIZE_TARGETS="rockfill cases_tests" scripts/sanitize.sh -R '^cases/'
set -e
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ROCKFILL_SANITIZE_BUILD:-$root/build-sanitize}
# set before the build too: catch_discover_tests runs the test programs
# to list their tests
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROCKFILL_SANITIZE=ON \
  -DROCKFILL_NATIVE=OFF
if [ -n "$ROCKFILL_SANITIZE_TARGETS" ]; then
  # shellcheck disable=SC2086
  cmake --build "$build" -j "$(nproc)" --target $ROCKFILL_SANITIZE_TARGETS
else
  cmake --build "$build" -j "$(nproc)"
fi
cd "$build"
ctest --output-on-failure -j "$(nproc)" "$@"
