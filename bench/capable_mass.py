"""Percent capable against the box mass on the floor-to-bench lift, and the local optima behind it
(docs/capacity.md, "Limitations"; tests/solve/test_capable_lifts.py).

    .venv/bin/python bench/capable_mass.py [--out docs/figures/capable_mass.md]

1. The default solve (`solve_task` with only the box mass changed) at 2 to 24 kg: outcome,
   Ipopt iterations (on a collocation fallback: the paper's that failed + the grid's), wall time,
   the structure that solved it, knee and trunk–thigh angles at
   lift-off and placement, percent capable of women and men.
2. At 16, 18 and 20 kg, other local optima of the same task: the paper transcription from its
   own guesses (multistart 3) and by continuation in the box mass (each kilogram from 12 kg
   warm-started from the last), the collocation grid of 80 nodes from its own guesses
   (multistart 3), by the same continuation on the grid, and from the paper motion of the same
   mass (its samples at the grid's nodes, torques by inverse dynamics). The objectives of the two
   transcriptions are not the same sum (the paper's sums 10 time sequences, the grid's integrates
   by Simpson's rule), so each motion is also scored by one measure: (10/T)·∫ L dt of the
   default objective's running cost L on 601 samples of the motion (trapezoid rule), the torques
   by inverse dynamics.
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "solve"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from figures import table, write  # noqa: E402
from liftsim.model.dynamics import inverse_dynamics  # noqa: E402
from liftsim.problem import constraints as con  # noqa: E402
from liftsim.problem import objectives as obj  # noqa: E402
from liftsim.problem.errors import SolveFailed  # noqa: E402
from liftsim.problem.resolved import resolve  # noqa: E402
from liftsim.problem.structure import structure_key  # noqa: E402
from liftsim.problem.task import parse_task  # noqa: E402
from liftsim.result import evaluate_task  # noqa: E402
from liftsim.solve import get_solver, solve_task  # noqa: E402
from test_human_posture import FLOOR_TO_BENCH  # noqa: E402

MASSES_KG = tuple(float(m) for m in range(2, 25, 2))
BASIN_MASSES_KG = (16.0, 18.0, 20.0)
CHAIN_FROM_KG = 12.0
GRID = 80
_COST: dict = {}


def task(mass: float, grid: int | None = None) -> dict:
    t = copy.deepcopy(FLOOR_TO_BENCH)
    t["box"]["mass"] = mass
    if grid:
        t["transcription"] = {"kind": "collocation", "n_nodes": grid}
    return t


def continuous_objective(r: dict, n: int = 601) -> float:
    """(10/T)·∫ L dt of the result's objective on n samples of its motion (torques by ID)."""
    tk = parse_task(r["task"])
    rt = resolve(tk)
    built, _ = get_solver(r["solver"]["structure_key"])
    x = np.asarray(r["solver"]["x_opt"], dtype=float)
    T = tk.duration
    t = np.linspace(0.0, T, n)
    q, qd, qdd = built.dense(x, rt.P, t)
    tau = evaluate_task(rt, q, qd, qdd)["tau"]
    if "L" not in _COST:
        a, b, P, qq, s = (ca.SX.sym(k, d) for k, d in (("tau", 5), ("qdd", 5), ("P", con.N_PARAMS), ("q", 5), ("s", 1)))
        _COST["L"] = ca.Function("L", [a, b, P, qq, s], [obj.running_cost(a, b, P, qq, s)]).map(n)
    L = np.asarray(_COST["L"](tau.T, qdd.T, np.asarray(rt.P, dtype=float).reshape(-1, 1), q.T, (t / T)[None, :])).ravel()
    return float(10.0 / T * np.trapezoid(L, t))


def grid_guess(grid_task: dict, r: dict) -> dict:
    """A warm start on the grid from any result's motion: its samples at the nodes, torques by ID."""
    tk = parse_task(grid_task)
    rt, N = resolve(tk), tk.transcription.n_nodes
    src = resolve(parse_task(r["task"]))
    built, _ = get_solver(r["solver"]["structure_key"])
    T = tk.duration
    q, qd, qdd = built.dense(np.asarray(r["solver"]["x_opt"]), src.P, np.linspace(0.0, T, N))
    tau = np.asarray(inverse_dynamics.map(N)(q.T, qd.T, qdd.T, rt.p_body, tk.box.mass)).T
    h, a0, a1 = T / (N - 1), qdd[:-1], qdd[1:]
    q_m, qd_m = q[:-1] + h / 2 * qd[:-1] + h**2 / 48 * (5 * a0 + a1), qd[:-1] + h / 8 * (3 * a0 + a1)
    tau_m = np.asarray(inverse_dynamics.map(N - 1)(q_m.T, qd_m.T, ((a0 + a1) / 2).T, rt.p_body, tk.box.mass)).T
    x0 = np.r_[np.hstack([q, qd, qdd, tau]).ravel(), tau_m.ravel()]
    return {"solver": {"x_opt": list(x0), "structure_key": structure_key(tk)}}


def _angles(r: dict) -> tuple[str, str]:
    a = r["trajectory"]["joint_angles_deg"]
    return f"{a['knee'][0]:.0f}°, {a['hip'][0]:.0f}°", f"{a['knee'][-1]:.0f}°, {a['hip'][-1]:.0f}°"


def _capable(r: dict) -> tuple[str, str]:
    c = r["analysis"]["capable"]
    return tuple(f"{c[g]['percent']:.1f} ({c[g]['joint']}, {c[g]['t_s']:.2f} s)" for g in ("women", "men"))


def sweep_rows() -> list[list[object]]:
    rows = []
    for m in MASSES_KG:
        t0 = time.perf_counter()
        try:
            r = solve_task(task(m))
        except SolveFailed as e:
            s = e.result["solver"] if e.result else {}
            rows.append([f"{m:g}", s.get("outcome", "failed"), s.get("iterations", ""), f"{time.perf_counter() - t0:.1f}",
                         "", "", "", "", "", e.reason.split(". (The solver")[0]])
            continue
        s = r["solver"]
        off, on = _angles(r)
        w, mn = _capable(r)
        its = s["iterations"] if "paper_iterations" not in s else f"{s['paper_iterations']} + {s['iterations']}"
        rows.append([f"{m:g}", s["outcome"], its, f"{time.perf_counter() - t0:.1f}", s["structure_key"],
                     off, on, w, mn, f"{continuous_objective(r):.2f}"])
    return rows


def _basin_row(m: float, how: str, r: dict | None) -> list[object]:
    if r is None:
        return [f"{m:g}", how, "no motion", "", "", "", "", ""]
    off, on = _angles(r)
    w, mn = _capable(r)
    return [f"{m:g}", how, f"{r['solver']['objective']:.2f}", f"{continuous_objective(r):.2f}", off, on, w, mn]


def _try(f):
    try:
        return f()
    except SolveFailed:
        return None


def basin_rows() -> list[list[object]]:
    chains: dict[str, dict[float, dict | None]] = {"paper": {}, "grid": {}}
    for kind, grid in (("paper", None), ("grid", GRID)):
        prev = None
        for m in np.arange(CHAIN_FROM_KG, max(BASIN_MASSES_KG) + 0.5, 1.0):
            r = _try(lambda: solve_task(task(float(m), grid), initial_guess=prev, try_harder=False))
            chains[kind][float(m)] = r
            prev = r or prev
    rows = []
    for m in BASIN_MASSES_KG:
        paper = _try(lambda: solve_task(task(m), multistart=3, try_harder=False))
        rows.append(_basin_row(m, "paper, own guesses (multistart 3)", paper))
        rows.append(_basin_row(m, f"paper, continuation from {CHAIN_FROM_KG:g} kg in 1 kg steps", chains["paper"][m]))
        rows.append(_basin_row(m, f"grid of {GRID}, own guesses (multistart 3)",
                               _try(lambda: solve_task(task(m, GRID), multistart=3, try_harder=False))))
        rows.append(_basin_row(m, f"grid of {GRID}, continuation from {CHAIN_FROM_KG:g} kg in 1 kg steps",
                               chains["grid"][m]))
        for label, src in (("own guesses", paper), ("continuation", chains["paper"][m])):
            if src is not None:
                rows.append(_basin_row(m, f"grid of {GRID}, from the paper motion ({label})",
                                       _try(lambda: solve_task(task(m, GRID), initial_guess=grid_guess(task(m, GRID), src),
                                                               try_harder=False))))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", help="write the figures to this Markdown file (docs/figures/capable_mass.md)")
    args = ap.parse_args()
    t0 = time.perf_counter()
    sweep = table(["box, kg", "outcome", "iterations", "wall s", "structure", "lift-off knee, trunk–thigh",
                   "placement knee, trunk–thigh", "women % (joint, t)", "men % (joint, t)", "(10/T)∫L dt"],
                  sweep_rows())
    basins = table(["box, kg", "motion", "objective (its transcription)", "(10/T)∫L dt", "lift-off knee, trunk–thigh",
                    "placement knee, trunk–thigh", "women % (joint, t)", "men % (joint, t)"], basin_rows())
    lines = ["## The default solve", "", *sweep, "",
             "Iterations \"a + b\": the paper transcription's a, every guess and continuation failing, then the "
             "collocation fallback's b.", "",
             "A refused mass: its reason (the static bound of problem/static_bound.py) in the last columns.", "",
             "## Local optima of the same task at 16, 18 and 20 kg", "", *basins]
    print("\n".join(lines))
    if args.out:
        write(args.out, "Percent capable against the box mass: the floor-to-bench lift",
              ("Percent capable against the box mass, and the local optima behind it. What each table holds: the docstring of bench/capable_mass.py; "
               f"what it shows: docs/capacity.md, \"Limitations\". Wall times on a shared machine "
               f"({os.cpu_count()} cores) are indicative; iterations are not."),
              lines, time.perf_counter() - t0)


if __name__ == "__main__":
    main()
