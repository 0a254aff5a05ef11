#!/usr/bin/env bash
# Set-up shared by demo.sh and test.sh: installs the missing Debian packages
# (apt, non-interactive), configures a Release build in build/ and builds it
# with all cores. Safe to run again: it skips what is already there.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# Everything comes from Debian 12 packages; deal.II brings PETSc (with
# MUMPS and hypre), MPI, p4est, Trilinos, TBB and Boost.
packages=(cmake g++ make git libdeal.ii-dev libeigen3-dev catch2 openmpi-bin
          gnuplot-nox clang-format nlohmann-json3-dev libcli11-dev libcsv-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" > /dev/null
else
  echo "setup: system packages present"
fi

# the build runs where it is made: optimised for this machine (-march=native)
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DROCKFILL_NATIVE=ON > /dev/null
cmake --build "$root/build" -j "$(nproc)"
