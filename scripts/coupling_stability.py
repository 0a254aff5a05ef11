#!/usr/bin/env python3
"""Stable region of the coupling interval against the wall modulus on the
small coupled oedometer (issue 7, stability).

    scripts/coupling_stability.py --specimen SPECIMEN.txt [--build build]
        [--output results/coupling_stability] [--jobs 2]
        [--moduli 1e7,1e8,1e9,2e11] [--intervals 10,100,1000]
        [--relaxations none,aitken] [--supports "clamped ends,back face"]
        [--stresses 1e5] [--duration 0.05] [--set "path=value"]...

Each variant loads the saved specimen (e.g. the specimen.txt of a run of
cases/oedometer_small.prm) to 100 kPa in the cell of
cases/oedometer_coupled_small.prm for at most `--duration` simulated
seconds, and reports how it ended: `stable` (ran to equilibrium or to the
duration with bounded energy, every member inside the cell, nothing
non-finite: the scene's containment check and the coupler's checks passed)
or `stopped` with the first words of the message that names the cause and
the remedy. `--supports` adds the side walls' supports as an axis (clamped
ends: bending plates; back face: liners on a rigid frame), `--stresses`
the loading stages. Writes stability.csv and stability.md.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--specimen", required=True)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--output", default=os.path.join(ROOT, "results", "coupling_stability"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--moduli", default="1e7,1e8,1e9,2e11")
    ap.add_argument("--intervals", default="10,100,1000")
    ap.add_argument("--relaxations", default="none,aitken")
    ap.add_argument("--supports", default="clamped ends")
    ap.add_argument("--stresses", default="1e5")
    ap.add_argument("--duration", type=float, default=0.05)
    ap.add_argument("--set", action="append", default=[], help="extra --set for every run")
    a = ap.parse_args()
    exe = os.path.join(a.build, "rockfill")
    if not os.access(exe, os.X_OK):
        sys.exit(f"coupling_stability: {exe} is not built")
    if not os.path.exists(a.specimen):
        sys.exit(f"coupling_stability: --specimen {a.specimen} does not exist")
    specimen = os.path.abspath(a.specimen)
    os.makedirs(a.output, exist_ok=True)
    variants = [(float(E), int(n), r, sup) for sup in a.supports.split(",")
                for E in a.moduli.split(",")
                for n in a.intervals.split(",") for r in a.relaxations.split(",")]

    def one(v):
        E, n, r, sup = v
        name = f"E{E:.0e}_n{n}_{r}_{sup.replace(' ', '_')}"
        out = os.path.join(a.output, name)
        cmd = [exe, "run", os.path.join(ROOT, "cases", "oedometer_coupled_small.prm"),
               "--output", out, "--quiet", "--set", "output/plots=false",
               "--set", "specimen/source=file", "--set", f"specimen/file={specimen}",
               "--set", f"loading/stresses={a.stresses}",
               "--set", f"loading/chain stresses={a.stresses.split(',')[0]}",
               "--set", f"fe walls/side wall supports={sup}",
               "--set", f"loading/max stage duration={a.duration:g}",
               "--set", f"fe walls/Young's modulus={E:g}",
               "--set", f"coupling/exchange interval={n}",
               "--set", f"coupling/relaxation={r}"]
        if r == "aitken":
            cmd += ["--set", "coupling/relaxation factor=0.1"]
        for x in a.set:
            cmd += ["--set", x]
        t0 = time.time()
        with open(out + ".log", "w") as f:
            rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
        wall = time.time() - t0
        row = {"youngs_modulus_Pa": E, "exchange_interval": n, "relaxation": r,
               "side_wall_supports": sup,
               "exit": rc, "wall_clock_s": round(wall, 1)}
        try:
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
            row["outcome"] = "stable" if s["status"] == "ok" else "stopped"
            row["reason"] = s.get("reason", "")
            st = s.get("stages", [])
            if st:
                row["equilibrium"] = "/".join("yes" if x["equilibrium"] else "no"
                                              for x in st)
                row["axial_strain"] = st[-1]["axial_strain"]
                row["steps"] = sum(x["steps"] for x in st)
            c = s.get("coupling", {})
            row["min_relaxation_factor"] = c.get("min_relaxation_factor", "")
            row["max_facet_step_m"] = c.get("max_facet_step_m", "")
        except (OSError, ValueError, KeyError):
            row["outcome"], row["reason"] = "stopped", "no summary"
        print(f"{name}: {row['outcome']} {row.get('reason', '')[:100]} ({wall:.0f} s)",
              flush=True)
        return row

    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        rows = list(pool.map(one, variants))
    cols = ["youngs_modulus_Pa", "side_wall_supports", "exchange_interval", "relaxation",
            "outcome", "equilibrium",
            "axial_strain", "steps", "min_relaxation_factor", "max_facet_step_m",
            "wall_clock_s", "reason"]
    with open(os.path.join(a.output, "stability.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    md = ["| E (Pa) | side walls | interval (steps) | relaxation | outcome "
          "| stage equilibrium | axial strain | wall-clock (s) | message |",
          "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['youngs_modulus_Pa']:.0e} | {r['side_wall_supports']} | "
                  f"{r['exchange_interval']} | "
                  f"{r['relaxation']} | {r['outcome']} | {r.get('equilibrium', '')} | "
                  f"{r.get('axial_strain', '')} | {r['wall_clock_s']} | "
                  f"{r.get('reason', '')[:240]} |")
    with open(os.path.join(a.output, "stability.md"), "w") as fh:
        fh.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
