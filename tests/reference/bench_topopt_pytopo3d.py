#!/usr/bin/env python3
"""Benchmark (not a test): medialcad topopt against stock pytopo3d (MIT, a Python port of Liu &
Tovar's top3d) on the 60 x 4 x 20 top3d cantilever, run in this one script, and medialcad's
time per iteration on a 1M-element box cantilever (200 x 100 x 50, MGCG). Medians of --repeat
runs; the load average before each run is recorded. Writes reports/bench_topopt.csv.

    sh tests/reference/setup_pytopo3d.sh    # once: tests/reference/.venv-pytopo3d
    tests/reference/.venv-pytopo3d/bin/python tests/reference/bench_topopt_pytopo3d.py \
        --medialcad target/release/medialcad

pytopo3d runs with its defaults on the same grid (its own filter, which misses neighbours, so it
stops after fewer iterations: compare the time per iteration); medialcad runs
studies/cantilever_top3d.toml (top3d's filter, OC, direct solver: nested-dissection Cholesky
in f32, the two halves of its first cut factorized at the same time, refined by CG to the f64
residual target, refactorized every iteration, the nodes of void elements left out). The 1M-element row's peak memory is the largest resident set of
the child processes (getrusage), i.e. that run's.
"""

import argparse
import csv
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

BIG_STUDY = """
[design_space]
region = {{ box = {{ min = [0.0, 0.0, 0.0], max = [{nx}.0, {ny}.0, {nz}.0] }} }}
element_size = 1.0
[optimization]
volfrac = 0.3
rmin = 1.5
maxloop = {loops}
solver = "mgcg"
[selectors]
support = {{ box = {{ min = [0.0, 0.0, 0.0], max = [0.0, {ny}.0, {nz}.0] }} }}
tip_line = {{ box = {{ min = [{nx}.0, 0.0, 0.0], max = [{nx}.0, {ny}.0, 0.0] }} }}
[[fixture]]
selector = "support"
[[load_case]]
name = "tip"
[[load_case.load]]
selector = "tip_line"
force = [0.0, 0.0, -1.0]
"""


def load_average():
    return os.getloadavg()[0]


def run_pytopo3d():
    """One stock pytopo3d run: (seconds, iterations)."""
    from pytopo3d.core.optimizer import top3d

    start = time.perf_counter()
    _, history = top3d(60, 4, 20, 0.3, 3.0, 1.5, 1e-9, tolx=0.01, maxloop=200, save_history=True, history_frequency=1)
    return time.perf_counter() - start, history["iteration_history"][-1]


def run_medialcad(binary, study, out):
    """One `medialcad topopt` run: (wall seconds, optimization-loop seconds, iterations)."""
    start = time.perf_counter()
    done = subprocess.run([binary, "-q", "topopt", str(study), "-o", str(out)], capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    loop = float(re.search(r"\(([0-9.]+) s\)\s*$", done.stdout.strip()).group(1))
    with open(out / "history.csv") as f:
        iterations = sum(1 for _ in f) - 1
    return wall, loop, iterations


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--medialcad", default=str(ROOT / "target/release/medialcad"))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--big-loops", type=int, default=3, help="SIMP iterations on the 1M-element grid")
    parser.add_argument("--output", default=str(ROOT / "reports/bench_topopt.csv"))
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        ours, theirs = [], []
        for _ in range(args.repeat):
            la = load_average()
            wall, loop, its = run_medialcad(args.medialcad, ROOT / "studies/cantilever_top3d.toml", tmp / "cantilever")
            ours.append((wall, its, la))
            la = load_average()
            seconds, its = run_pytopo3d()
            theirs.append((seconds, its, la))
            print(f"medialcad {ours[-1][0]:.1f} s / {ours[-1][1]} it, pytopo3d {seconds:.1f} s / {its} it", file=sys.stderr)
        for code, runs in (("medialcad", ours), ("pytopo3d 0.3.0 (stock)", theirs)):
            per_it = statistics.median(r[0] / r[1] for r in runs)
            rows.append({
                "case": "top3d cantilever 60x4x20 (4,800 elements)",
                "code": code,
                "elements": 60 * 4 * 20,
                "iterations": statistics.median(r[1] for r in runs),
                "total_s": round(statistics.median(r[0] for r in runs), 2),
                "per_iteration_s": round(per_it, 4),
                "load_average": " ".join(f"{r[2]:.1f}" for r in runs),
            })
        speedup = rows[1]["per_iteration_s"] / rows[0]["per_iteration_s"]
        rows[0]["notes"] = (
            f"time per iteration {speedup:.1f}x faster than pytopo3d (target 10x); nested-dissection Cholesky in f32, "
            "its two halves factorized at once and the separator's Schur complement densely, refined by CG to "
            "residual 1e-8 from the previous displacements, refactorized per iteration, void nodes left out "
            "(symbolic analysis per rebuild); wall time including start-up and output"
        )
        rows[1]["notes"] = "stock filter (misses neighbours), scipy/pypardiso direct solve"
        big = tmp / "big.toml"
        nx, ny, nz = 200, 100, 50
        big.write_text(BIG_STUDY.format(nx=nx, ny=ny, nz=nz, loops=args.big_loops))
        la = load_average()
        wall, loop, its = run_medialcad(args.medialcad, big, tmp / "big")
        peak_gb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024 / 1e9
        rows.append({
            "case": f"box cantilever {nx}x{ny}x{nz} ({nx * ny * nz:,} elements)",
            "code": "medialcad (MGCG)",
            "elements": nx * ny * nz,
            "iterations": its,
            "total_s": round(wall, 1),
            "per_iteration_s": round(loop / its, 2),
            "load_average": f"{la:.1f}",
            "notes": f"grid rounded up to 200x104x56 for the multigrid, the padding's nodes left out (3.1M unknowns, {peak_gb:.1f} GB peak); per iteration = "
            "optimization loop time (with the final 1e-8 solve) / iterations, setup and output excluded; one run",
        })
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp_out = out.with_suffix(".csv.tmp")
    with open(tmp_out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=["case", "code", "elements", "iterations", "total_s", "per_iteration_s", "load_average", "notes"])
        writer.writeheader()
        writer.writerows(rows)
    tmp_out.replace(out)
    for r in rows:
        print(r)


if __name__ == "__main__":
    main()
