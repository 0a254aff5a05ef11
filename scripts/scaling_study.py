#!/usr/bin/env python3
"""Cost per step against member count (issue 10, "Scaling").

The dense benchmark's settled packing (cases/data/bench_dense_packing.txt,
6000 disks in a 0.5 m wide cell under a top wall at 0.419 m) is tiled
n x n times (1, 2, 4: 6000, 24 000, 96 000 disks; copies side by side and
stacked, no overlap since every disk lies inside its tile), and
cases/bench_dense.prm is run on each tiling with the cell widened to match.
Each run's `results/throughput` (compression stage: member-steps/s, wall
clock, steps) gives the cost per step; the log-log slope of cost per step
against member count is fitted by least squares (linear cost: slope 1).

Runs are one at a time (timings stay honest); run on a quiet machine.

    scripts/scaling_study.py --build build --output results/scaling [--tiles 1,2,4]
        [--threads 1] [--steps 5000] [--repeats 1]

Writes OUTPUT/scaling.csv and scaling.json (the slope) and prints a table.
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_packing(path):
    header, rows = [], []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                header.append(s)
                continue
            x, y, r = (float(v) for v in s.split()[:3])
            rows.append((x, y, r))
    return header, rows


def header_value(header, key):
    for h in header:
        parts = h[1:].split()
        if parts and parts[0] == key:
            return parts[1:]
    raise SystemExit(f"scaling_study: packing header has no '{key}'")


def write_tiled(path, header, rows, n):
    x0, x1, y0, y1 = (float(v) for v in header_value(header, "box"))
    top = float(header_value(header, "top_wall")[0])
    w, h = x1 - x0, top - y0
    # the settled disks press on the cell walls by up to ~2e-8 m: copies
    # side by side then overlap by as much, i.e. the contact the wall had
    tol = 1e-6
    for x, y, r in rows:
        if x - r < x0 - tol or x + r > x1 + tol or y - r < y0 - tol or y + r > top + tol:
            raise SystemExit("scaling_study: a disk leaves its tile; cannot tile")
    with open(path, "w") as f:
        f.write(f"# the dense benchmark packing tiled {n} x {n} (scripts/scaling_study.py)\n")
        f.write("# dim 2\n")
        f.write(f"# N {len(rows) * n * n}\n")
        f.write(f"# box {x0} {x0 + n * w} {y0} {y0 + n * h + (y1 - top)}\n")
        f.write(f"# top_wall {y0 + n * h}\n")
        for key in ("density", "radius_range"):
            try:
                f.write(f"# {key} {' '.join(header_value(header, key))}\n")
            except SystemExit:
                pass
        f.write("# columns x y r (m)\n")
        for i in range(n):
            for j in range(n):
                for x, y, r in rows:
                    f.write(f"{x + i * w:.15g} {y + j * h:.15g} {r:.15g}\n")
    return n * w


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--output", default=os.path.join(ROOT, "results", "scaling"))
    ap.add_argument("--tiles", default="1,2,4")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--repeats", type=int, default=1)
    a = ap.parse_args()
    try:
        tiles = [int(t) for t in a.tiles.split(",")]
    except ValueError:
        print(f"scaling_study: --tiles = '{a.tiles}' is not a list of integers", file=sys.stderr)
        return 2
    if not tiles or min(tiles) < 1:
        print(f"scaling_study: --tiles = '{a.tiles}': each tiling must be >= 1", file=sys.stderr)
        return 2
    if a.steps < 100 or a.threads < 1 or a.repeats < 1:
        print("scaling_study: --steps >= 100, --threads >= 1, --repeats >= 1", file=sys.stderr)
        return 2
    exe = os.path.join(a.build, "rockfill")
    scene = os.path.join(ROOT, "cases", "bench_dense.prm")
    header, rows = read_packing(os.path.join(ROOT, "cases", "data", "bench_dense_packing.txt"))
    os.makedirs(a.output, exist_ok=True)
    table = []
    for n in tiles:
        packing = os.path.join(a.output, f"packing_{n}x{n}.txt")
        width = write_tiled(packing, header, rows, n)
        best = None
        for k in range(a.repeats):
            out = os.path.join(a.output, f"run_{n}x{n}_{k}")
            cmd = [exe, "run", scene, "--output", out, "--force", "--quiet",
                   "--threads", str(a.threads),
                   "--set", f"box/width={width}",
                   "--set", f"packing/file={packing}",
                   "--set", f"compression/max steps={a.steps}"]
            subprocess.run(cmd, check=True)
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
            tp = s["results"]["throughput"]
            row = {"tiles": n, "members": tp["members"], "steps": tp["steps"],
                   "wall_clock_s": tp["wall_clock_s"],
                   "cost_per_step_s": tp["wall_clock_s"] / tp["steps"],
                   "member_steps_per_second": tp["member_steps_per_second"],
                   "peak_memory_MB": s.get("resources", {}).get("peak_memory_MB")}
            if best is None or row["cost_per_step_s"] < best["cost_per_step_s"]:
                best = row
        table.append(best)
        print(f"{best['members']:8d} members: {best['cost_per_step_s'] * 1e3:.3f} ms/step, "
              f"{best['member_steps_per_second']:.3g} member-steps/s, "
              f"{best['peak_memory_MB']} MB", flush=True)
    # least-squares slope of log(cost) against log(members)
    slope = None
    if len(table) >= 2:
        xs = [math.log(r["members"]) for r in table]
        ys = [math.log(r["cost_per_step_s"]) for r in table]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / \
            sum((x - mx) ** 2 for x in xs)
    with open(os.path.join(a.output, "scaling.csv"), "w") as f:
        keys = list(table[0].keys())
        f.write(",".join(keys) + "\n")
        for r in table:
            f.write(",".join(str(r[k]) for k in keys) + "\n")
    with open(os.path.join(a.output, "scaling.json"), "w") as f:
        json.dump({"threads": a.threads, "rows": table, "loglog_slope": slope}, f, indent=1)
    if slope is not None:
        print(f"log-log slope of cost per step against members: {slope:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
