#!/usr/bin/env bash
# Quick start 1/2: set-up (packages, Release build in build/), then the
# default scene. Prints where its results and plots are.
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
