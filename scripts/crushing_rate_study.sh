#!/usr/bin/env bash
# Rate study of the single-particle crushing test: the whole campaign of
# cases/crushing_campaign.prm (same grains, same seeds) at several platen
# speeds. Prints, per speed, the pooled sigma0 and m and the largest and
# mean relative change of a test's F_f against the next slower speed.
#   scripts/crushing_rate_study.sh [SPEEDS...]   (default 0.1 0.05 0.025 0.0125 0.00625)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
speeds=("$@")
[ "${#speeds[@]}" -gt 0 ] || speeds=(0.1 0.05 0.025 0.0125 0.00625)
out="$root/results/crushing_rate_study"
mkdir -p "$out"
for v in "${speeds[@]}"; do
  "$root/build/rockfill" run "$root/cases/crushing_campaign.prm" --quiet \
    --set "crushing/platen speed=$v" --set output/plots=false --output "$out/v_$v" > /dev/null
done
python3 - "$out" "${speeds[@]}" <<'PY'
import csv, json, sys
out, speeds = sys.argv[1], sys.argv[2:]
def ff(v):
    return [float(r["F_f_N"]) for r in csv.DictReader(open(f"{out}/v_{v}/tests.csv"))]
print("speed_m_per_s  sigma0_MPa  m      max|dF_f|/F_f  mean|dF_f|/F_f  (vs the next slower speed)")
for k, v in enumerate(speeds):
    s = json.load(open(f"{out}/v_{v}/summary.json"))["results"]["statistics"]["pooled"]["regression"]
    line = "%-14s %-11.4g %-6.4g" % (v, s["sigma0_Pa"] / 1e6, s["m"])
    if k + 1 < len(speeds):
        a, b = ff(v), ff(speeds[k + 1])
        d = [abs(x - y) / y for x, y in zip(a, b) if y > 0]
        line += " %-14.4f %-14.4f" % (max(d), sum(d) / len(d))
    print(line)
PY
