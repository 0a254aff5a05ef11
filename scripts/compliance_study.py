#!/usr/bin/env python3
"""Wall-compliance study of the coupled oedometer (issue 7, item 5).

One specimen (made once by the rigid-wall scene and saved) is loaded in
cells of FE walls from steel to 0.1 GPa and of two wall thicknesses; the
table gives, per (E, thickness), the axial strain at the peak stress
(1 MPa), K0 and the broken bonds there, the largest wall deflection and
the run's status and wall-clock, against the rigid-wall run of the same
specimen. Plots: strain, K0 and deflection against E, and the stress-strain
curves.

    scripts/compliance_study.py [--build build] [--output results/compliance_study]
        [--jobs 2] [--moduli 200e9,70e9,3e9,0.1e9] [--thicknesses 0.02,0.04]
        [--stresses "1e5,2e5,5e5,1e6,5e5,2e5,1e5"] [--set "path=value"]...
        [--variant "E,t[,path=value;path=value...]"]...

`--variant` (repeatable) replaces the cross product of --moduli and
--thicknesses by explicit cells, each with its own settings (the remedies
the scene names for soft walls: a smaller `coupling/exchange interval`,
`coupling/relaxation`, `fe walls/side wall supports = back face`); they
come after the automatic ones and win. The table names them.

Every variant is `rockfill run cases/oedometer_coupled_small.prm` with
`--set` overrides (E, the side wall, base and platen thickness, the saved
specimen, the schedule); walls softer than 1e10 Pa use Aitken relaxation
(the plain staggered scheme diverges when the bed is stiffer than the
wall; see the stable region in
docs/measurements/2026-12-13-coupled-oedometer-studies.md). Only the
Python standard library and gnuplot (for the plots) are used.
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, log):
    t0 = time.time()
    with open(log, "w") as f:
        rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    return rc, time.time() - t0


def peak_row(folder):
    """The stage-end row at the peak stress and its summary."""
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    rows = []
    if os.path.exists(os.path.join(folder, "stages.csv")):
        with open(os.path.join(folder, "stages.csv")) as f:
            rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    peak = max(rows, key=lambda r: r["target_stress_Pa"]) if rows else None
    return s, peak


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--output", default=os.path.join(ROOT, "results", "compliance_study"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--moduli", default="200e9,70e9,3e9,0.1e9")
    ap.add_argument("--thicknesses", default="0.02,0.04")
    ap.add_argument("--stresses", default="1e5,2e5,5e5,1e6,5e5,2e5,1e5")
    ap.add_argument("--set", action="append", default=[], help="extra --set for every run")
    ap.add_argument("--table-only", action="store_true",
                    help="run nothing: the table and plots of the finished "
                         "variant folders in --output (with --rigid)")
    ap.add_argument("--variant", action="append", default=[],
                    help="E,t[,path=value;path=value...]: one cell with its own "
                         "settings (replaces the --moduli x --thicknesses product)")
    ap.add_argument("--rigid", default="",
                    help="reuse this finished rigid run (its specimen.txt and "
                         "stages.csv, same schedule) instead of running it")
    ap.add_argument("--seeds", default="",
                    help="extra seeds of the rigid scene (new specimens): the "
                         "scatter of the peak strain between seeds")
    a = ap.parse_args()

    exe = os.path.join(a.build, "rockfill")
    if not os.access(exe, os.X_OK):
        sys.exit(f"compliance_study: {exe} is not built (--build names the build folder)")
    try:
        moduli = [float(x) for x in a.moduli.split(",")]
        thicknesses = [float(x) for x in a.thicknesses.split(",")]
    except ValueError as e:
        sys.exit(f"compliance_study: --moduli/--thicknesses: {e}")
    if any(E <= 0 for E in moduli) or any(t <= 0 for t in thicknesses):
        sys.exit("compliance_study: moduli and thicknesses must be positive")
    # variants: (E, t, [extra settings])
    variants = [(E, t, []) for t in thicknesses for E in moduli]
    if a.variant:
        variants = []
        for v in a.variant:
            parts = v.split(",", 2)
            try:
                E, t = float(parts[0]), float(parts[1])
            except (ValueError, IndexError):
                sys.exit(f"compliance_study: --variant '{v}': expected E,t[,settings]")
            if E <= 0 or t <= 0:
                sys.exit(f"compliance_study: --variant '{v}': E and t must be positive")
            extra = [x.strip() for x in parts[2].split(";")] if len(parts) > 2 else []
            if any("=" not in x for x in extra):
                sys.exit(f"compliance_study: --variant '{v}': settings are path=value")
            variants.append((E, t, extra))
        thicknesses = sorted({t for _, t, _ in variants})
    os.makedirs(a.output, exist_ok=True)
    chains = a.stresses.split(",")[0]
    common = ["--quiet", "--set", f"loading/stresses={a.stresses}",
              "--set", f"loading/chain stresses={chains}"]
    for s in a.set:
        common += ["--set", s]

    # 1. the specimen, with the rigid-wall reference run
    rigid = os.path.join(a.output, "rigid")
    if a.rigid:
        rigid, rc, wall = os.path.abspath(a.rigid), 0, float("nan")
        try:
            with open(os.path.join(rigid, "summary.json")) as fh:
                wall = json.load(fh).get("timings_s", {}).get("total", wall)
        except (OSError, ValueError):
            pass
    else:
        rc, wall = run([exe, "run", os.path.join(ROOT, "cases", "oedometer_small.prm"),
                        "--output", rigid] + common, os.path.join(a.output, "rigid.log"))
    specimen = os.path.join(rigid, "specimen.txt")
    if rc != 0 or not os.path.exists(specimen):
        sys.exit(f"compliance_study: the rigid run failed (see {a.output}/rigid.log)")
    print(f"rigid walls: {wall:.0f} s wall-clock", flush=True)

    # 2. the coupled variants on the saved specimen
    scene = os.path.join(ROOT, "cases", "oedometer_coupled_small.prm")

    def short(x):
        # "coupling/exchange interval=10" -> "exchange_interval10"
        k, val = x.split("=", 1)
        return (k.split("/")[-1].replace(" ", "_") + val).replace(" ", "_")

    def variant_name(v):
        E, t, extra = v
        return f"E{E:.3g}_t{t:g}" + "".join("_" + short(x) for x in extra)

    def one(v):
        E, t, extra = v
        name = variant_name(v)
        out = os.path.join(a.output, name)
        cmd = [exe, "run", scene, "--output", out,
               "--set", "specimen/source=file", "--set", f"specimen/file={specimen}",
               "--set", f"fe walls/Young's modulus={E:g}",
               "--set", f"fe walls/side wall thickness={t:g}",
               "--set", f"fe walls/base thickness={t:g}",
               "--set", f"fe walls/platen thickness={t:g}"] + common
        if E < 1e10:
            cmd += ["--set", "coupling/relaxation=aitken",
                    "--set", "coupling/relaxation factor=0.2"]
        for x in extra:
            cmd += ["--set", x]
        if a.table_only:
            try:
                with open(os.path.join(out, "summary.json")) as fh:
                    wall = json.load(fh).get("timings_s", {}).get("total", float("nan"))
            except (OSError, ValueError):
                wall = float("nan")
            return name, out, 0, wall
        rc, wall = run(cmd, out + ".log")
        print(f"{name}: exit {rc}, {wall:.0f} s wall-clock", flush=True)
        return name, out, rc, wall

    def rigid_seed(seed):
        out = os.path.join(a.output, f"rigid_seed{seed}")
        rc, wall = run([exe, "run", os.path.join(ROOT, "cases", "oedometer_small.prm"),
                        "--output", out, "--set", f"scene/seed={seed}"] + common,
                       out + ".log")
        print(f"rigid, seed {seed}: exit {rc}, {wall:.0f} s wall-clock", flush=True)
        return seed, out, rc, wall

    seeds = [int(x) for x in a.seeds.split(",") if x.strip()] if not a.table_only else []
    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        seed_runs = list(pool.map(rigid_seed, seeds))
        results = list(pool.map(one, variants))

    # 3. the table
    s, p = peak_row(rigid)
    table = [{"youngs_modulus_Pa": "rigid", "thickness_m": "", "settings": "",
              "status": s["status"],
              "axial_strain_at_peak": p["axial_strain"], "K0_at_peak": p["K0"],
              "broken_bonds_percent_at_peak": p["broken_bonds_percent"],
              "max_wall_deflection_m": 0.0, "platen_compliance_strain": 0.0,
              "wall_clock_s": wall, "reason": ""}]
    for (E, t, extra), (name, out, rc, wall) in zip(variants, results):
        auto = ["relaxation=aitken", "relaxation factor=0.2"] if E < 1e10 else []
        row = {"youngs_modulus_Pa": E, "thickness_m": t, "wall_clock_s": wall,
               "settings": "; ".join(auto + [x.split("/")[-1] for x in extra])}
        try:
            s, p = peak_row(out)
            row["status"] = s["status"]
            row["reason"] = s.get("reason", "")
        except (OSError, ValueError):
            s, p = {}, None
            row["status"], row["reason"] = "failed", "no summary"
        if p and row["status"] == "ok":
            row.update({"axial_strain_at_peak": p["axial_strain"], "K0_at_peak": p["K0"],
                        "broken_bonds_percent_at_peak": p["broken_bonds_percent"],
                        "max_wall_deflection_m": max(p["max_side_wall_deflection_m"],
                                                     p["max_platen_deflection_m"],
                                                     p["max_base_deflection_m"]),
                        "platen_compliance_strain": p["platen_compliance_strain"]})
        elif s.get("stages"):
            # stopped after the peak stage: its figures from summary.json
            # (no deflections there); the status says it stopped
            peak = max(s["stages"], key=lambda x: x["target_stress_Pa"])
            if peak["target_stress_Pa"] >= max(float(x) for x in a.stresses.split(",")):
                row.update({"axial_strain_at_peak": peak["axial_strain"],
                            "K0_at_peak": peak["K0"],
                            "broken_bonds_percent_at_peak": peak["broken_bonds_percent"]})
                row["reason"] = "after the peak stage: " + row["reason"]
        table.append(row)
    cols = ["youngs_modulus_Pa", "thickness_m", "settings", "status", "axial_strain_at_peak",
            "K0_at_peak", "broken_bonds_percent_at_peak", "max_wall_deflection_m",
            "platen_compliance_strain", "wall_clock_s", "reason"]
    with open(os.path.join(a.output, "compliance.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in table:
            w.writerow(r)
    md = ["| E (Pa) | wall thickness (m) | settings | status | axial strain at 1 MPa "
          "| K0 at 1 MPa | broken bonds (%) | max wall deflection (m) | platen correction "
          "| wall-clock (s) |",
          "|---|---|---|---|---|---|---|---|---|---|"]

    def f(x, fmt):
        return format(x, fmt) if isinstance(x, float) else str(x)

    for r in table:
        md.append("| " + " | ".join([
            f(r["youngs_modulus_Pa"], ".3g"), f(r["thickness_m"], "g"), r["settings"],
            r["status"] + (f" ({r['reason'][:300]})" if r.get("reason") else ""),
            f(r.get("axial_strain_at_peak", ""), ".5f"), f(r.get("K0_at_peak", ""), ".3f"),
            f(r.get("broken_bonds_percent_at_peak", ""), ".2f"),
            f(r.get("max_wall_deflection_m", ""), ".3g"),
            f(r.get("platen_compliance_strain", ""), ".3g"),
            f(r["wall_clock_s"], ".0f")]) + " |")
    with open(os.path.join(a.output, "compliance.md"), "w") as fh:
        fh.write("\n".join(md) + "\n")
    print("\n".join(md))

    # the seed scatter: peak strains of the rigid runs of every seed
    if seeds:
        strains = [table[0]["axial_strain_at_peak"]]
        for seed, out, rc, wall in seed_runs:
            try:
                strains.append(peak_row(out)[1]["axial_strain"])
            except (OSError, ValueError, TypeError):
                pass
        n = len(strains)
        mean = sum(strains) / n
        sd = (sum((x - mean) ** 2 for x in strains) / (n - 1)) ** 0.5 if n > 1 else 0.0
        text = (f"seed scatter (rigid walls, {n} specimens): peak strains "
                + ", ".join(f"{x:.5f}" for x in strains)
                + f"; mean {mean:.5f}, standard deviation {sd:.5f}")
        print(text)
        with open(os.path.join(a.output, "seed_scatter.txt"), "w") as fh:
            fh.write(text + "\n")

    # 4. plots (gnuplot): strain, K0 and deflection against E; the curves
    if shutil.which("gnuplot") is None:
        print("compliance_study: gnuplot not found, no plots")
        return
    for t in thicknesses:
        with open(os.path.join(a.output, f"vs_E_t{t:g}.dat"), "w") as fh:
            fh.write("# E_Pa axial_strain K0 max_deflection_m\n")
            for r in sorted(table[1:], key=lambda r: r["youngs_modulus_Pa"]):
                if r["thickness_m"] == t and "max_wall_deflection_m" in r:
                    fh.write(f"{r['youngs_modulus_Pa']:g} {r['axial_strain_at_peak']:.8g} "
                             f"{r['K0_at_peak']:.8g} {r['max_wall_deflection_m']:.8g}\n")
    rig = table[0]
    for png, col, ylab, logy in [("strain_vs_E.png", 2, "axial strain at 1 MPa", False),
                                 ("k0_vs_E.png", 3, "K0 at 1 MPa", False),
                                 ("deflection_vs_E.png", 4, "max wall deflection (m)", True)]:
        plots = [f"'vs_E_t{t:g}.dat' using 1:{col} with linespoints pt 7 title 't = {t:g} m'"
                 for t in thicknesses]
        if col == 2:
            plots.append(f"{rig['axial_strain_at_peak']} with lines dt 2 title 'rigid walls'")
        if col == 3:
            plots.append(f"{rig['K0_at_peak']} with lines dt 2 title 'rigid walls'")
        gp = (f"set terminal pngcairo size 900,600\nset output '{png}'\nset logscale x\n"
              + ("set logscale y\n" if logy else "")
              + f"set xlabel \"wall Young's modulus (Pa)\"\nset ylabel '{ylab}'\nset grid\n"
              + "set key top right\nplot " + ", ".join(plots) + "\n")
        subprocess.run(["gnuplot"], input=gp, text=True, cwd=a.output)
    curves = [f"'{rigid}/stages.csv' using 6:4 every ::1 with linespoints title 'rigid'"]
    for (E, t, extra), (name, out, rc, wall) in zip(variants, results):
        if os.path.exists(os.path.join(out, "stages.csv")):
            curves.append(f"'{name}/stages.csv' using 6:4 every ::1 with linespoints "
                          f"title '{name}'")
    gp = ("set terminal pngcairo size 1000,700\nset output 'stress_strain.png'\n"
          "set datafile separator ','\nset xlabel 'axial strain (specimen, corrected)'\n"
          "set ylabel 'axial stress (Pa)'\nset grid\nset key left top\nplot "
          + ", \\\n  ".join(curves) + "\n")
    subprocess.run(["gnuplot"], input=gp, text=True, cwd=a.output)
    print(f"compliance_study: table and plots in {a.output}/")


if __name__ == "__main__":
    main()
