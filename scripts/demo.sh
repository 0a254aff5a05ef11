#!/usr/bin/env bash
# Quick start 1/2: set-up (packages, Release build in build/), then the
# default scene. Prints where its results and plots are, then whether its
# figures match those README.md shows.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
# the main job: a small oedometer (30 grains) in deformable steel walls
# (deal.II FE bodies coupled to the DEM); `--force` because results/demo is
# the demo's own folder (an earlier demo of another scene may be there)
scene="$root/cases/oedometer_coupled_small.prm"
out="$root/results/demo"
echo "demo: running $scene (a few minutes)"
"$root/build/rockfill" run "$scene" --output "$out" --force
echo "demo: results in $out (summary.json, history.csv, stages.csv, wall profiles;"
echo "      ParaView: members.pvd contacts.pvd bonds.pvd and the FE walls' .pvd files)"
echo "demo: plots: $(cd "$out" && ls ./*.png 2>/dev/null | tr '\n' ' ')"
# The README's figures are those of the build scripts/setup.sh makes on a
# 2-core x86-64 machine; another compiler, CPU or build option can change a
# granular run's trajectory by round-off, so a difference is a warning, not
# a failure of the demo.
if ! command -v python3 > /dev/null; then
  echo "demo: warning: python3 not found; the figures were not compared with README.md"
else
  status=0
  python3 "$root/scripts/readme_figures.py" --check "$out" || status=$?
  if [ "$status" -eq 0 ]; then
    echo "demo: the run matches the figures in README.md"
  elif [ "$status" -eq 1 ]; then
    echo "demo: warning: the run differs from the figures in README.md (above);"
    echo "      a build on another machine or with other options can follow another"
    echo "      trajectory (README.md, 'What the demo shows')"
  else
    echo "demo: warning: the figures could not be compared with README.md (above)"
  fi
fi
