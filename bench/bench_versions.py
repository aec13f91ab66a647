"""Warm solve times of two versions of the engine, side by side (docs/engine.md, "Speed").

    .venv/bin/python bench/bench_versions.py --before /path/to/other/checkout [--rounds 3 --runs 11]

The other checkout (e.g. `git worktree add /tmp/before <commit>`) and this one are imported in
alternating fresh processes; each solves the seed lift (default settings and seed preset) and
the floor-to-bench lift of tests/solve/test_human_posture.py once to build, then `--runs` times
warm. Prints, per lift, the range over the rounds of the median `solve_task` wall time, the
median Ipopt time and iterations of each version, and the ratio of the medians. No assertions.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

CHILD = r"""
import importlib.util, json, statistics, sys, time
from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK
from liftsim.solve import solve_task
spec = importlib.util.spec_from_file_location("posture", sys.argv[2])
posture = importlib.util.module_from_spec(spec)
spec.loader.exec_module(posture)
out = {}
for name, task in (("seed lift, default", SEED_TASK), ("seed lift, seed preset", SEED_PRESET_TASK),
                   ("floor to bench, default", posture.FLOOR_TO_BENCH)):
    solve_task(task)
    wall, ipopt, iters = [], [], []
    for _ in range(int(sys.argv[1])):
        t0 = time.perf_counter()
        r = solve_task(task)
        wall.append(time.perf_counter() - t0)
        ipopt.append(r["solver"]["solve_time_s"])
        iters.append(r["solver"]["iterations"])
    out[name] = [statistics.median(wall), statistics.median(ipopt), statistics.median(iters)]
print(json.dumps(out))
"""


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--before", required=True, help="another checkout of the repository")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--runs", type=int, default=11)
    args = ap.parse_args()
    trees = {"before": Path(args.before).resolve(), "now": HERE.parent}
    posture = HERE.parent / "tests" / "solve" / "test_human_posture.py"  # the same lifts for both
    res: dict[str, list[dict]] = {k: [] for k in trees}
    for _ in range(args.rounds):
        for k, root in trees.items():
            env = dict(os.environ, PYTHONPATH=str(root / "backend"), OPENBLAS_NUM_THREADS="1")
            o = subprocess.run([sys.executable, "-c", CHILD, str(args.runs), str(posture)], env=env,
                               capture_output=True, text=True, check=True)
            res[k].append(json.loads(o.stdout.strip().splitlines()[-1]))
    print(f"{'lift':26s} {'before: solve_task s (Ipopt s, iterations)':44s} {'now':44s} now/before")
    for name in res["before"][0]:
        cols = []
        for k in trees:
            rows = [r[name] for r in res[k]]
            w = [x[0] for x in rows]
            cols.append((min(w), max(w), statistics.median(x[1] for x in rows), rows[0][2], statistics.median(w)))
        (b0, b1, bi, bn, bm), (a0, a1, ai, an, am) = cols
        print(f"{name:26s} {f'{b0:.3f}-{b1:.3f} ({bi:.3f}, {bn:.0f})':44s} {f'{a0:.3f}-{a1:.3f} ({ai:.3f}, {an:.0f})':44s} "
              f"{am / bm:.2f}x")


if __name__ == "__main__":
    main()
