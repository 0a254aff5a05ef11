#!/usr/bin/env bash
# Quick start 1/2: set-up (packages, Release build in build/), then the
# default scene. Prints where its results and plots are.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
scene="$root/cases/box_demo.prm"
out="$root/results/demo"
echo "demo: running $scene"
"$root/build/rockfill" run "$scene" --output "$out"
echo "demo: results in $out (summary.json, history.csv, ParaView: members.pvd contacts.pvd walls.pvd)"
echo "demo: plots: $(cd "$out" && ls ./*.png 2>/dev/null | tr '\n' ' ')"
