"""Engine speed, side by side (targets, docs/engine.md "Speed": paper ≤ 0.1 s median warm, colloc-60 ≤ 1 s,
cold fresh-process seed solve ≤ 3 s). Prints medians; no assertions.

    .venv/bin/python bench/bench_engine.py [--runs 20]

"solve" is the Ipopt call alone (solver.solve_time_s); "solve_task" adds the deterministic
initial guess (IK) and the result assembly. CPU seconds are printed beside wall seconds
because this machine is shared (wall time inflates under load).
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK
from liftsim.solve import solve_task
import figures  # noqa: E402  (bench/, the script's own directory)


def _warm(task: dict, runs: int) -> dict:
    solve_task(task)  # build (excluded)
    ipopt, wall, cpu, iters = [], [], [], []
    for _ in range(runs):
        c0, t0 = time.process_time(), time.perf_counter()
        r = solve_task(task)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        ipopt.append(r["solver"]["solve_time_s"])
        iters.append(r["solver"]["iterations"])
    return {"solve_s": statistics.median(ipopt), "solve_task_s": statistics.median(wall),
            "solve_task_cpu_s": statistics.median(cpu), "iterations": statistics.median(iters),
            "build_s": r["solver"]["build_time_of_cached_solver_s"], "runs": runs}


def _cold(runs: int) -> dict:
    exe = str(Path(sys.executable).with_name("liftsim"))
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "seed.json")
        Path(path).write_text(json.dumps(SEED_TASK))
        wall, cpu = [], []
        for _ in range(runs):
            r0 = os.times()
            t0 = time.perf_counter()
            subprocess.run([exe, "solve", path, "-o", os.path.join(d, "r.json"), "--quiet"], check=True)
            wall.append(time.perf_counter() - t0)
            r1 = os.times()
            cpu.append((r1.children_user - r0.children_user) + (r1.children_system - r0.children_system))
    return {"wall_s": statistics.median(wall), "cpu_s": statistics.median(cpu), "runs": runs}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--colloc-runs", type=int, default=7)
    ap.add_argument("--cold-runs", type=int, default=5)
    a = ap.parse_args()
    default = _warm(SEED_TASK, a.runs)
    seed = _warm(SEED_PRESET_TASK, a.runs)
    col = _warm(dict(copy.deepcopy(SEED_TASK), transcription={"kind": "collocation", "n_nodes": 60}), a.colloc_runs)
    cold = _cold(a.cold_runs)
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"{'case':<34}{'median Ipopt s':>16}{'solve_task s':>14}{'cpu s':>8}{'iters':>7}{'build s':>9}  target")
    for label, r, target in (("seed lift, default settings, warm", default, "≤ 0.15 s"),
                             ("seed lift, seed preset, warm", seed, "≤ 0.1 s"),
                             ("collocation 60, warm", col, "≤ 1 s")):
        print(f"{label:<34}{r['solve_s']:>16.4f}{r['solve_task_s']:>14.4f}"
              f"{r['solve_task_cpu_s']:>8.3f}{r['iterations']:>7.0f}{r['build_s']:>9.2f}  {target}")
    print(f"{'cold liftsim solve (default)':<34}{'':>16}{cold['wall_s']:>14.4f}{cold['cpu_s']:>8.3f}{'':>7}{'':>9}  ≤ 3 s")


if __name__ == "__main__":
    figures.run(main, "engine", "Engine speed",
                         "Warm solves of the seed lift (default settings and seed preset), collocation 60 warm, and cold `liftsim solve` in fresh processes (docs/benchmarks.md).")
