"""Collocation build and solve against the grid size: the NLP written out node by node
("unrolled", `Collocation(flat=False)`) and the stages mapped over the grid ("mapped", the
default: transcription/mapped.py), side by side in one run. Prints medians; no assertions.

    .venv/bin/python bench/bench_build.py [--runs 3] [--nodes 20 40 80 160]

Every measurement is a fresh process (so "build" includes what a worker or a CLI call pays
once: for "mapped" also the stage Functions and their derivatives). Per process, with the seed
lift on N collocation nodes:
- build: the Collocation constructor (NLP, derivatives, nlpsol), wall seconds;
- cold: build + the first solve_task (IK guess, Ipopt, result assembly), wall seconds;
- warm: Ipopt's time of a repeated solve of the same task (solver.solve_time_s), median of 5;
- *_cpu: the same in CPU seconds of the process (time.process_time), which inflates less than
  wall time on a shared machine; cc_s: CPU seconds of the C compiler, which runs only when the
  stage libraries are not in the cache yet (transcription/native.py; 0 when they are).
The load average is printed because the machine is shared (wall time inflates under load).
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import statistics
import subprocess
import sys
import time
import figures  # noqa: E402  (bench/, the script's own directory)


def _one(n_nodes: int, flat: bool) -> dict:
    from liftsim import solve
    from liftsim.problem.task import SEED_TASK
    from liftsim.transcription.collocation import Collocation

    task = dict(copy.deepcopy(SEED_TASK), transcription={"kind": "collocation", "n_nodes": n_nodes})
    t0, c0, cc0 = time.perf_counter(), time.process_time(), _children_cpu()
    built = Collocation(n_nodes=n_nodes, flat=flat)
    build, build_cpu, cc = time.perf_counter() - t0, time.process_time() - c0, _children_cpu() - cc0
    solve._CACHE[solve.structure_key(task)] = built
    first = solve.solve_task(task)
    cold, cold_cpu = time.perf_counter() - t0, time.process_time() - c0
    warm, warm_cpu = [], []
    for _ in range(5):
        c1 = time.process_time()
        warm.append(solve.solve_task(task)["solver"]["solve_time_s"])
        warm_cpu.append(time.process_time() - c1)
    return {"build_s": build, "build_cpu_s": build_cpu, "cc_s": cc, "cold_s": cold, "cold_cpu_s": cold_cpu,
            "warm_s": statistics.median(warm), "warm_cpu_s": statistics.median(warm_cpu),
            "objective": first["solver"]["objective"], "iterations": first["solver"]["iterations"]}


def _children_cpu() -> float:
    t = os.times()
    return t.children_user + t.children_system


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=3, help="fresh processes per cell")
    ap.add_argument("--nodes", type=int, nargs="+", default=[20, 40, 80, 160])
    ap.add_argument("--one", nargs=2, metavar=("N", "MODE"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        print(json.dumps(_one(int(args.one[0]), args.one[1] == "mapped")))
        return
    load0 = os.getloadavg()
    rows = {}
    for n in args.nodes:
        for mode in ("unrolled", "mapped"):
            runs = [json.loads(subprocess.run([sys.executable, __file__, "--one", str(n), mode], check=True,
                                              capture_output=True, text=True).stdout.splitlines()[-1])
                    for _ in range(args.runs)]
            rows[n, mode] = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
            print(f"  {n} nodes {mode}: " + ", ".join(f"{k} {v:.4g}" for k, v in rows[n, mode].items()), flush=True)
    load1 = os.getloadavg()
    print(f"\nseed lift, collocation; medians of {args.runs} fresh processes; load average "
          f"{load0[0]:.1f} before, {load1[0]:.1f} after (2 cores)")
    print(f"{'nodes':>5} | {'build s':>17} | {'warm solve s':>17} | {'cold build+solve s':>19} | objective diff | "
          "mapped CPU s: build, warm, cold")
    print(f"{'':>5} | {'unrolled':>8} {'mapped':>8} | {'unrolled':>8} {'mapped':>8} | {'unrolled':>9} {'mapped':>9} |")
    for n in args.nodes:
        u, m = rows[n, "unrolled"], rows[n, "mapped"]
        print(f"{n:>5} | {u['build_s']:8.2f} {m['build_s']:8.2f} | {u['warm_s']:8.3f} {m['warm_s']:8.3f} | "
              f"{u['cold_s']:9.2f} {m['cold_s']:9.2f} | {abs(u['objective'] - m['objective']):14.1e} | "
              f"{m['build_cpu_s']:.2f}, {m['warm_cpu_s']:.3f}, {m['cold_cpu_s']:.2f}")
    if 40 in args.nodes and 160 in args.nodes:
        for mode in ("unrolled", "mapped"):
            print(f"{mode}: build 160 / build 40 = {rows[160, mode]['build_s'] / rows[40, mode]['build_s']:.2f}")


if __name__ == "__main__":
    if "--one" in sys.argv:  # a child of the run below: its JSON only
        main()
    else:
        figures.run(main, "build", "Collocation build and solve against the grid size",
                    "Mapped and unrolled collocation, fresh process per cell (docs/benchmarks.md).")
