#!/usr/bin/env python3
"""The demo's figures in README.md, written from a run or checked against one.

    scripts/readme_figures.py --write RESULTS_DIR [--readme README.md]
    scripts/readme_figures.py --check RESULTS_DIR [--readme README.md]

RESULTS_DIR is the output folder of the demo scene
(cases/oedometer_coupled_small.prm; scripts/demo.sh writes results/demo).
The figures come from its summary.json and stages.csv and fill the block of
README.md between the lines

    <!-- demo-figures:begin -->
    <!-- demo-figures:end -->

--write replaces that block. --check compares the figures of the run, at the
precision the README prints, with those the README shows, names each one that
differs and exits with status 1 (0 when all agree, 2 on a missing or
unreadable file or block).
"""

import argparse
import csv
import json
import os
import re
import sys

BEGIN = "<!-- demo-figures:begin -->"
END = "<!-- demo-figures:end -->"


def stress_text(pa):
    """A stress in the unit a reader expects: kPa below 1 MPa, else MPa."""
    if abs(pa) >= 1e6:
        return f"{pa / 1e6:.3g} MPa"
    return f"{pa / 1e3:.3g} kPa"


def figures(results_dir):
    """The (label, value) rows of the README's block, from one run."""
    with open(os.path.join(results_dir, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    if summary.get("status") != "ok":
        raise ValueError(f"{results_dir}/summary.json: status is "
                         f"'{summary.get('status')}', not 'ok'")
    r = summary["results"]
    c = summary["counts"]
    with open(os.path.join(results_dir, "stages.csv"), encoding="utf-8") as f:
        stages = [row for row in csv.DictReader(f)]
    targets = [float(s["target_stress_Pa"]) for s in stages if int(s["stage"]) > 0]
    peak, last = max(targets), targets[-1]
    return [
        ("grains / clumps / members / bonds",
         f"{c['grains']} / {c['clumps']} / {c['members']} / {c['bonds']}"),
        ("initial void ratio e0 (solids = grain circles)",
         f"{r['initial_void_ratio']:.3f}"),
        (f"axial strain at the peak stage ({stress_text(peak)})",
         f"{100 * r['axial_strain_at_peak']:.2f} %"),
        (f"residual axial strain (after unloading to {stress_text(last)})",
         f"{100 * r['residual_axial_strain']:.2f} %"),
        ("bonds broken at the peak stage",
         f"{r['broken_bonds_percent_at_peak']:.2f} %"),
    ]


def block(rows):
    lines = [BEGIN, "| figure | value |", "|---|---|"]
    lines += [f"| {label} | {value} |" for label, value in rows]
    lines.append(END)
    return "\n".join(lines)


def readme_block(text, readme):
    m = re.search(re.escape(BEGIN) + r"(.*?)" + re.escape(END), text, re.S)
    if not m:
        raise ValueError(f"{readme}: no block between '{BEGIN}' and '{END}'")
    return m


def shown(block_text):
    """The (label -> value) rows the README shows."""
    rows = {}
    for line in block_text.splitlines():
        cells = [x.strip() for x in line.strip().strip("|").split("|")]
        if len(cells) == 2 and cells[0] not in ("figure", "---"):
            rows[cells[0]] = cells[1]
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--write", metavar="RESULTS_DIR")
    mode.add_argument("--check", metavar="RESULTS_DIR")
    ap.add_argument("--readme", default=os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "README.md"))
    a = ap.parse_args()
    results_dir = a.write or a.check
    try:
        rows = figures(results_dir)
        with open(a.readme, encoding="utf-8") as f:
            text = f.read()
        m = readme_block(text, a.readme)
    except (OSError, ValueError, KeyError) as e:
        print(f"readme_figures: error: {e}", file=sys.stderr)
        return 2
    if a.write:
        new = text[:m.start()] + block(rows) + text[m.end():]
        with open(a.readme, "w", encoding="utf-8") as f:
            f.write(new)
        print(f"readme_figures: {len(rows)} figures written to {a.readme}")
        return 0
    readme_rows = shown(m.group(1))
    bad = 0
    for label, value in rows:
        if label not in readme_rows:
            print(f"readme_figures: '{label}' = {value} in the run, "
                  f"not shown in the README")
            bad += 1
        elif readme_rows[label] != value:
            print(f"readme_figures: '{label}': the README shows "
                  f"{readme_rows[label]}, this run gives {value}")
            bad += 1
    for label in readme_rows:
        if label not in dict(rows):
            print(f"readme_figures: '{label}' is shown in the README but not "
                  f"computed from a run")
            bad += 1
    if bad:
        return 1
    print(f"readme_figures: all {len(rows)} figures of {results_dir} "
          f"match the README")
    return 0


if __name__ == "__main__":
    sys.exit(main())
