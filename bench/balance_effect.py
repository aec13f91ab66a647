"""What holding the centre of pressure on the feet changes (docs/model.md, "Balance"): task
`balance` "feet" (the default) against "none", on the seed lift, the floor-to-bench lift of
tests/solve/test_human_posture.py and the 50 lifts of tests/solve/test_random_suite.py.

    .venv/bin/python bench/balance_effect.py [--out docs/figures/balance.md]

Per lift and mode: the centre of pressure's range over the lift (analysis.balance, x from the
ankle, the result's own route: second differences of the sampled motion) against heel and toe,
the time it spends outside the feet, the ankle and trunk–thigh angles at placement, and Ipopt's
iterations. For the random suite: how many converge, how many keep the centre of pressure on the
feet on every sample, and the iterations and CPU seconds of the 50 solves in all.
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))
sys.path.insert(0, str(HERE.parent / "tests" / "solve"))

import figures  # noqa: E402
from liftsim.problem.errors import SolveFailed  # noqa: E402
from liftsim.problem.task import SEED_TASK  # noqa: E402
from liftsim.solve import solve_task  # noqa: E402
from test_human_posture import FLOOR_TO_BENCH  # noqa: E402
from test_random_suite import random_tasks  # noqa: E402

MODES = ("feet", "none")


def _with(task: dict, balance: str) -> dict:
    t = copy.deepcopy(task)
    t["balance"] = balance
    return t


def lift_row(name: str, task: dict, balance: str) -> list[object]:
    try:
        r = solve_task(_with(task, balance))
    except SolveFailed as e:
        return [name, balance, f"not solved: {str(e)[:80]}…", "", "", "", ""]
    b = r["analysis"]["balance"]
    x = np.asarray(b["cop_x_m"]) * 100
    t = np.asarray(r["trajectory"]["t"])
    outside = np.asarray(b["cop_margin_m"]) < 0
    dt = float(np.sum(np.diff(t)[outside[:-1]])) if outside.any() else 0.0
    a = r["trajectory"]["joint_angles_deg"]
    return [name, balance, f"{x.min():+.1f} to {x.max():+.1f} cm (heel {100 * b['heel_x']:+.1f}, toe {100 * b['toe_x']:+.1f})",
            f"{dt:.2f} s of {t[-1]:.2f} s", f"ankle {a['ankle'][-1]:.0f}°, trunk–thigh {a['hip'][-1]:.0f}°",
            r["solver"]["iterations"], "yes" if b["cop_inside_throughout"] else "no"]


def suite_row(balance: str) -> list[object]:
    ok = inside = iters = 0
    c0 = time.process_time()
    tasks = random_tasks()
    for task in tasks:
        try:
            r = solve_task(_with(task, balance))
        except SolveFailed:
            continue
        ok += 1
        iters += r["solver"]["iterations"]
        inside += bool(r["analysis"]["balance"]["cop_inside_throughout"])
    return [balance, f"{ok} of {len(tasks)}", f"{inside} of {len(tasks)}", iters, f"{time.process_time() - c0:.1f} s"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=Path, default=figures.FIGURES / "balance.md")
    args = ap.parse_args()
    t0 = time.perf_counter()
    rows = []
    for name, task in (("seed lift", SEED_TASK), ("floor to bench", FLOOR_TO_BENCH)):
        for balance in MODES:
            rows.append(lift_row(name, task, balance))
            print(rows[-1], flush=True)
    lines = figures.table(["lift", "balance", "centre of pressure, from the ankle", "outside the feet",
                           "at placement", "iterations", "on the feet throughout"], rows)
    rows = []
    for balance in MODES:
        rows.append(suite_row(balance))
        print(rows[-1], flush=True)
    lines += ["", "The 50 lifts of tests/solve/test_random_suite.py, solved one after another in this process:", ""]
    lines += figures.table(["balance", "converged", "on the feet on every sample", "iterations in all", "CPU"], rows)
    figures.write(args.out, "Balance: the centre of pressure held on the feet, and not",
                  "Task `balance` \"feet\" (the default) against \"none\" (docs/model.md, \"Balance\").", lines,
                  time.perf_counter() - t0)


if __name__ == "__main__":
    main()
