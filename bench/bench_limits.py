"""Limits on the whole trajectory, and what they cost: the default limit_checks "adaptive"
(constraint generation, liftsim.refine) side by side with the seed's node-only checks ("nodes",
the sparse mode) and 27 fixed check times ("dense"), in one run. Prints medians; no assertions.

    .venv/bin/python bench/bench_limits.py [--runs 5] [--modes adaptive,nodes,dense]

Cases, all on the default body (1.70 m, 65 kg) with each mode:
- seed-like: the seed lift with box mass 4, 9, 16 kg × duration 1.0, 1.2, 1.4 s (9 tasks),
  each solved warm (its solvers built beforehand) `--runs` times; median over all solves;
- random: the 50 tasks of tests/solve/test_random_suite.py, once each, warm: median and worst wall
  time, iterations, and how many meet every limit on every dense sample (independent
  re-check, tests/_constraint_check.check_dense_limits).
Targets (default mode): seed-like ≤ 0.15 s median; random median ≤ 0.3 s, worst ≤ 2 s.
"""

from __future__ import annotations

import argparse
import copy
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "tests" / "solve"))  # test_random_suite

from _constraint_check import check_dense_limits  # noqa: E402
from test_random_suite import random_tasks  # noqa: E402

from liftsim.problem.errors import SolveFailed  # noqa: E402
from liftsim.problem.task import SEED_TASK  # noqa: E402
from liftsim.solve import prepare, solve_task, structure_key  # noqa: E402
import figures  # noqa: E402  (bench/, the script's own directory)


def _with_checks(task: dict, mode: str) -> dict:
    return dict(copy.deepcopy(task), transcription={"kind": "paper", "limit_checks": mode})


def seed_like() -> list[dict]:
    out = []
    for m in (4.0, 9.0, 16.0):
        for d in (1.0, 1.2, 1.4):
            t = copy.deepcopy(SEED_TASK)
            t["box"]["mass"], t["duration"], t["name"] = m, d, f"seed-like {m} kg {d} s"
            out.append(t)
    return out


def _solve(task: dict):
    t0 = time.perf_counter()
    try:
        r = solve_task(task)
    except SolveFailed as exc:
        return time.perf_counter() - t0, exc.result, False
    return time.perf_counter() - t0, r, True


def run_mode(mode: str, runs: int) -> dict:
    prepare(structure_key(_with_checks(SEED_TASK, mode)))  # builds are not timed
    wall, ipopt, iters = [], [], []
    for task in seed_like():
        task = _with_checks(task, mode)
        for _ in range(runs):
            dt, r, _ok = _solve(task)
            wall.append(dt)
            ipopt.append(r["solver"]["solve_time_s"])
            iters.append(r["solver"]["iterations"])
    rw, rit, n_ok, n_valid, n_rounds = [], [], 0, 0, 0
    for task in random_tasks():
        dt, r, ok = _solve(_with_checks(task, mode))
        rw.append(dt)
        rit.append(r["solver"]["iterations"])
        n_ok += ok
        n_valid += ok and not check_dense_limits(r)
        n_rounds += len(r["solver"].get("refinement", {}).get("rounds", []))
    return {"seed_wall": statistics.median(wall), "seed_ipopt": statistics.median(ipopt),
            "seed_iters": statistics.median(iters), "rand_wall": statistics.median(rw), "rand_worst": max(rw),
            "rand_iters": statistics.median(rit), "rand_iters_max": max(rit), "ok": n_ok, "valid": n_valid,
            "n": len(rw), "rounds": n_rounds}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--modes", default="adaptive,nodes,dense")
    a = ap.parse_args()
    modes = a.modes.split(",")
    res = {m: run_mode(m, a.runs) for m in modes}
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; default body, warm solvers")
    print(f"{'limit_checks':<13}{'seed-like s':>12}{'Ipopt s':>9}{'iters':>6}"
          f"{'random med s':>14}{'worst s':>9}{'iters med/max':>15}{'solved':>8}{'valid everywhere':>18}{'rounds':>8}")
    for m in modes:
        r = res[m]
        print(f"{m:<13}{r['seed_wall']:>12.3f}{r['seed_ipopt']:>9.3f}{r['seed_iters']:>6.0f}"
              f"{r['rand_wall']:>14.3f}{r['rand_worst']:>9.3f}{r['rand_iters']:>8.0f}/{r['rand_iters_max']:<6.0f}"
              f"{r['ok']:>5}/{r['n']}{r['valid']:>15}/{r['n']}{r['rounds']:>8}")
    if "adaptive" in res and "nodes" in res:
        a_, n_ = res["adaptive"], res["nodes"]
        print(f"adaptive / nodes: seed-like {a_['seed_wall'] / n_['seed_wall']:.2f}×, "
              f"random median {a_['rand_wall'] / n_['rand_wall']:.2f}×")
    print("targets (adaptive): seed-like ≤ 0.15 s median; random median ≤ 0.3 s, worst ≤ 2 s")


if __name__ == "__main__":
    figures.run(main, "limits", "Limits on the whole trajectory, and what they cost",
                         "The default limit checks (adaptive) beside the node-only and 27 fixed checks, on seed-like tasks and the random suite (docs/benchmarks.md).")
