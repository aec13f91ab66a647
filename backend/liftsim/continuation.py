"""Trying harder before saying "not_found": the collocation grid from the paper transcription's
nearest motion, continuation from an easier neighbour, the grid from its own guesses.

When no initial guess of a task converges (and no static bound says it is impossible,
problem/static_bound.py), the collocation grid is first started from the paper transcription's
nearest motion (`nearest`, `on_collocation_grid` with `warm_only`; liftsim.solve solve_with_band).
When that gives no motion, the same task is solved from the solution of a neighbour that is
easier in one workplace number: slower (the duration × SLOWER, at most the longest task), lighter
(the box mass × LIGHTER), or both. A neighbour has the same structure key (only NLP parameters
change), so its design vector is a warm start for the task (liftsim.solve warm_guess); when the
neighbour itself does not converge the next one is tried. The first neighbour whose warm start
converges gives the task's solution (a local optimum of the same problem; `solver.continuation`
names the neighbour). A warm start that converges at the time sequences but cannot hold its
limits between them ends the continuation: the collocation grid starts from that motion
(`nearest`, `on_collocation_grid`). docs/workplace.md, "Outcomes".
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

from liftsim.problem.resolved import resolve
from liftsim.problem.task import DURATION_MAX_S

if TYPE_CHECKING:
    import numpy as np

SLOWER = 1.5
LIGHTER = 0.5
# iterations of any one solve of a warm start from a neighbour: one that needs more is not near its
# neighbour and is given up for the next neighbour (the warm starts that gave a motion on the
# floor-to-bench variants took far fewer, their rounds included: bench/bench_variants.py, CHANGELOG.md)
WARM_MAX_ITER = 300


def neighbours(task) -> list[tuple[str, Any]]:
    """(label, task) of the easier neighbours, in the order they are tried."""
    slow = min(task.duration * SLOWER, DURATION_MAX_S)
    light = task.box.model_copy(update={"mass": task.box.mass * LIGHTER})
    out = []
    if slow > task.duration:
        out.append((f"duration {slow:.2f} s", task.model_copy(update={"duration": slow})))
    if task.box.mass > 0:
        out.append((f"box {light.mass:g} kg", task.model_copy(update={"box": light})))
        if slow > task.duration:
            out.append((f"box {light.mass:g} kg, duration {slow:.2f} s",
                        task.model_copy(update={"box": light, "duration": slow})))
    return out


def continue_from_neighbours(run: dict, built, rt, progress: Callable | None, slot_solver) -> tuple[dict, dict]:
    """(run, record): `run` (liftsim.solve solve_guesses) replaced by the first converged warm
    start from a neighbour; `record` lists every neighbour tried, its outcome and iterations.
    The attempts and times of every solve tried are added to the returned run."""
    from liftsim.solve import solve_guesses  # the engine: solve imports this module lazily

    tried = []
    attempts, solve_s, guess_s = list(run["attempts"]), run["solve_time_s"], run["guess_time_s"]
    own = list(run.get("near", []))  # the task's own solves' final points (not the neighbours')
    out = run
    for label, easier in neighbours(rt.task):
        rt_n = resolve(easier)
        near = solve_guesses(built, rt_n, None, 1, progress, slot_solver)
        entry = {"neighbour": label, "neighbour_success": near["best"]["success"],
                 "neighbour_iterations": sum(a["iterations"] for a in near["attempts"])}
        solve_s, guess_s = solve_s + near["solve_time_s"], guess_s + near["guess_time_s"]
        attempts += [{**a, "initial_guess": f"neighbour ({label}): {a['initial_guess']}"} for a in near["attempts"]]
        if near["best"]["success"]:
            # the warm start alone: the task's own IK guesses already failed
            warm = solve_guesses(built, rt, near["best"]["x"], 1, progress, slot_solver, ik_fallback=False,
                                 max_iter=WARM_MAX_ITER)
            solve_s, guess_s = solve_s + warm["solve_time_s"], guess_s + warm["guess_time_s"]
            own += warm["near"]
            attempts += [{**a, "initial_guess": f"warm from neighbour ({label})"} for a in warm["attempts"]]
            entry.update(success=warm["best"]["success"], iterations=warm["best"]["iterations"])
            if not entry["success"] and any(n["at_nodes"] for n in warm["near"]):
                # converged at the time sequences, its limits broken only between them: the spline
                # does not hold this motion's limits, and the next neighbour's warm start comes back
                # to the same point; the collocation grid goes on from it (`nearest`)
                entry["limits_not_held_between"] = True
                tried.append(entry)
                break
            if entry["success"]:
                best = dict(warm["best"], label=f"continuation: {label}")
                tried.append(entry)
                out = {"best": best, "attempts": attempts, "solve_time_s": solve_s, "guess_time_s": guess_s,
                       "near": own}
                return out, {"tried": tried, "from": label}
        tried.append(entry)
    return {"best": run["best"], "attempts": attempts, "solve_time_s": solve_s, "guess_time_s": guess_s,
            "near": own}, {"tried": tried, "from": None}


COLLOCATION_NODES = (40, 80)  # the grids a paper-transcription task falls back to, coarse first
# a grid solution whose dense samples go deeper than this into a surface or the body is not taken:
# the rows' smoothing shift (1.1 mm, problem/constraints.py) and what a grid cuts between its nodes
DENSE_CLEARANCE_TOL_M = 0.005


# the grid's warm start from the paper transcription's nearest motion (`nearest`): a warm start
# that needs more is not near it, and the grid's own IK guesses follow
GRID_WARM_MAX_ITER = 150


def nearest(run: dict) -> "np.ndarray | None":
    """The design vector of the paper transcription's motion nearest to a solution of the task,
    or None: of the task's own solves (run["near"], liftsim.solve solve_guesses; its
    continuation's warm starts included), one that converged at the time sequences and broke
    its limits only between them, the lowest objective first; else the first solve's final point
    (Ipopt's, where it gave up). Direct collocation holds the limits on its grid, not on the
    paper's 10 sequences, and from this motion it converges in a few dozen iterations where its
    own IK guesses can take hundreds or fail (bench/bench_variants.py)."""
    near = run.get("near") or []
    if not near:
        return None
    at_nodes = sorted((n for n in near if n["at_nodes"]), key=lambda n: n["f"])
    return (at_nodes or near)[0]["x"]


def on_collocation_grid(task, solve_task: Callable, progress: Callable | None = None,
                        motion: Callable | None = None, warm_only: bool = False,
                        tried: list[dict] | None = None) -> dict | None:
    """The task's result on a direct-collocation grid when its paper transcription found no
    motion (None when it is already collocation, or no grid gives a motion that keeps out of the
    surfaces and the body on every dense sample: collocation holds its rows at nodes and
    midpoints only, and between them a coarse grid can cut a bench's corner). The result's task
    is the one solved (its `transcription` the grid's); `solver.transcription_fallback` says so,
    and lists the grids tried before it (`grids_tried`: grid, outcome, iterations, Ipopt time, and
    `warm_only`, the pass it was tried in). `motion(t)` → (q, q̇, q̈) (the paper's `dense` of
    `nearest`): each grid starts from it (at most GRID_WARM_MAX_ITER iterations), then, unless
    `warm_only`, from its own IK guesses. `tried`: the caller's list of the grids tried so far,
    appended to, so that a second pass's result lists the first pass's grids too."""
    from liftsim.problem.errors import SolveFailed
    from liftsim.problem.structure import structure_key
    from liftsim.solve import CAPACITY_SUFFIX, get_solver

    if task.transcription.kind != "paper" or (warm_only and motion is None):
        return None
    tried = [] if tried is None else tried
    for n_nodes in COLLOCATION_NODES:
        grid = type(task).model_validate({**task.model_dump(mode="json"),
                                          "transcription": {"kind": "collocation", "n_nodes": n_nodes}})
        seed = None
        if motion is not None:  # the key solve_task gives the grid (liftsim.solve solve_with_band)
            rt_grid = resolve(grid, None, grid.capacity)
            key = structure_key(grid) + (f"/{CAPACITY_SUFFIX}" if rt_grid.strength_held else "")
            x0 = get_solver(key)[0].guess_from(rt_grid, motion)
            seed = {"solver": {"x_opt": [float(v) for v in x0], "structure_key": key}}
        try:
            result = solve_task(grid, progress=progress, try_harder=False, initial_guess=seed,
                                warm_max_iter=GRID_WARM_MAX_ITER, ik_fallback=not warm_only)
        except SolveFailed as e:
            s = e.result["solver"]
            tried.append({"n_nodes": n_nodes, "outcome": s["outcome"], "iterations": s["iterations"],
                          "solve_time_s": s["solve_time_s"], "warm_only": warm_only})
            continue
        s = result["solver"]
        deepest = min(s.get("min_surface_clearance_m", 0.0), s.get("min_dense_clearance_m", 0.0))
        if deepest < -DENSE_CLEARANCE_TOL_M:
            tried.append({"n_nodes": n_nodes, "outcome": f"cuts a surface or the body by {-1000 * deepest:.1f} mm",
                          "iterations": s["iterations"], "solve_time_s": s["solve_time_s"], "warm_only": warm_only})
            continue
        s["transcription_fallback"] = {
            "from": task.transcription.model_dump(mode="json"), "to": {"kind": "collocation", "n_nodes": n_nodes},
            "note": (f"the paper transcription (10 time sequences) found no motion, from its own guesses"
                     + ("" if warm_only else " or from an easier neighbour")
                     + f"; this motion is the same task solved by direct collocation on {n_nodes} nodes"
                     + (", started from the paper transcription's nearest motion"
                        if s.get("initial_guess") == "warm:x_opt" else "")),
            "grids_tried": list(tried),  # the grids tried before it (both passes), not taken
        }
        return result
    return None
