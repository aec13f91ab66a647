"""Build (cached per structure) and solve a lifting task; returns the contract's Result dict.

Build once, solve many (STYLE.md): every task number is an NLP parameter, so the compiled
solver depends only on `structure_key(task)` (problem/structure.py: transcription kind, n_nodes,
objective family[, "dense" or "adaptive" limit checks]) and is kept in a module-level cache for
the life of the process. CasADi solvers are not thread-safe: solve in processes, not threads.
Every result, a failed one included, carries its `analysis` (liftsim.analysis.analyse).
"""

from __future__ import annotations

import functools
import itertools
import time
from typing import Any, Callable

import numpy as np

from liftsim import refine
from liftsim.failure_words import unbalanced_without
from liftsim.analysis import analyse
from liftsim.problem import constraints as con
from liftsim.problem.clearance import SURFACE_ENDS, obstacle_ends
from liftsim.problem.errors import SolveFailed
from liftsim.problem.observed import adjusted, band_stages, moved_targets, observations
from liftsim.problem.reach import check_reach
from liftsim.problem.resolved import resolve
from liftsim.problem.task import parse_task, task_body
from liftsim.problem.structure import parse_structure_key, structure_key
from liftsim.failure_reasons import strength_shortfall, worst_violations
from liftsim.result import build_result
from liftsim.transcription import collocation, paper
from liftsim.transcription.common import Transcription

__all__ = ["get_solver", "prepare", "slot_solver_of", "solve_guesses", "solve_task", "structure_key", "warm_guess"]

_CACHE: dict[str, Transcription] = {}
MAX_ATTEMPTS = 3  # deterministic multistart: fallback initial guesses only after a failure


# the surface sets whose check-slot solvers `prepare` builds: both surfaces obstacles, only the
# end's (a lift from the floor) and only the start's (a lift to the floor or under a shelf);
# a task with neither builds its own on first use
ENDS_PREPARED = (SURFACE_ENDS, ("end",), ("start",))
CAPACITY_SUFFIX = "capacity"  # a key's last part when the solver has the strength rows (problem/capacity.py)


def _split_capacity(key: str) -> tuple[str, bool]:
    """(the key without its capacity suffix, whether it had one)."""
    head, _, last = key.rpartition("/")
    return (head, True) if last == CAPACITY_SUFFIX else (key, False)


def _slots_key(key: str, n_slots: int, retry: bool = False, ends: tuple[str, ...] = SURFACE_ENDS) -> str:
    """The key of a check-slot solver that limit_checks "adaptive" re-solves with (`retry`: the
    one with a larger barrier for a round that did not converge, liftsim.refine; `ends`: the
    surfaces whose clearance rows it carries, clearance.obstacle_ends; "no_start" and so on name
    those it leaves out)."""
    key, capacity = _split_capacity(key)
    kind, n_nodes, family, _ = parse_structure_key(key)
    return (f"{kind}/{n_nodes}/{family}/slots/{n_slots}" + ("/retry" if retry else "")
            + "".join(f"/no_{end}" for end in SURFACE_ENDS if end not in ends)
            + (f"/{CAPACITY_SUFFIX}" if capacity else ""))


def get_solver(key: str) -> tuple[Transcription, bool]:
    """(built, reused): the compiled transcription for a structure key (problem/structure.py)."""
    base, capacity = _split_capacity(key)
    kind, n_nodes, family, extra = parse_structure_key(base)
    if extra == ("adaptive",):  # its first solve is the node-only NLP's
        key, extra = f"{kind}/{n_nodes}/{family}" + (f"/{CAPACITY_SUFFIX}" if capacity else ""), ()
    if key in _CACHE:
        return _CACHE[key], True
    tma = family == "tma_constraint"
    if kind == "paper":
        built = paper.Paper(tma_constraint=tma, dense_limits=extra == ("dense",),
                            n_slots=int(extra[1]) if extra[:1] == ("slots",) else 0, capacity=capacity,
                            retry="retry" in extra[2:],
                            surface_ends=tuple(end for end in SURFACE_ENDS if f"no_{end}" not in extra[2:]))
    elif kind == "collocation":
        built = collocation.Collocation(n_nodes=n_nodes, tma_constraint=tma, capacity=capacity)
    else:
        raise ValueError(f"transcription.kind: unknown transcription {kind!r}")
    _CACHE[key] = built
    return built, False


def _run(built: Transcription, x0, P, bounds, progress, max_iter: int | None = None, **warm) -> tuple[dict, dict, float]:
    """One Ipopt solve; `warm` may carry lam_x0, lam_g0 (multipliers of a previous solve);
    `max_iter`: stop (unconverged) after that many iterations, below the solver's own limit."""
    lbx, ubx, lbg, ubg = bounds
    cb = built.callback
    cb.progress, cb.lbg, cb.ubg, cb.iteration, cb.max_iter = progress, lbg, ubg, 0, max_iter
    t0 = time.perf_counter()
    try:
        sol = built.solver(x0=x0, p=built.full_params(P) if len(P) == con.N_PARAMS else P,
                           lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, **warm)
    finally:
        cb.progress, cb.max_iter = None, None
    return sol, dict(built.solver.stats()), time.perf_counter() - t0


def prepare(key: str) -> None:
    """Build the solvers a task of structure `key` uses, before any job pays for them: the NLP
    itself and, for limit_checks "adaptive", every check-slot solver (liftsim.refine; the seed
    lift's constraint generation needs the larger one), for each surface set of ENDS_PREPARED.
    Each is a fraction of a second to build (docs/engine.md, "Speed")."""
    get_solver(key)
    if parse_structure_key(_split_capacity(key)[0])[3] == ("adaptive",):
        for n_slots, ends in itertools.product(refine.SLOT_SIZES, ENDS_PREPARED):
            get_solver(_slots_key(key, n_slots, ends=ends))


def warm_guess(initial_guess: dict | None, key: str, built: Transcription) -> tuple[np.ndarray | None, str]:
    """(x0, note) from a previous result: its `solver.x_opt` when its structure key equals
    `key` (same transcription, same design vector); else (None, the reason it is not used)."""
    if initial_guess is None:
        return None, ""
    solver = initial_guess.get("solver") if isinstance(initial_guess, dict) else None
    if not isinstance(solver, dict) or solver.get("x_opt") is None:
        return None, "initial_guess: the result has no solver.x_opt; cold (IK) guess used"
    their_key = solver.get("structure_key")
    if their_key != key:
        return None, (f"initial_guess: structure key {their_key!r} differs from this task's {key!r}; "
                      "cold (IK) guess used")
    try:
        x0 = np.asarray(solver["x_opt"], dtype=float).ravel()
    except (TypeError, ValueError):
        return None, "initial_guess: solver.x_opt is not a list of numbers; cold (IK) guess used"
    if x0.size != built.nx or not np.isfinite(x0).all():
        return None, (f"initial_guess: solver.x_opt has {x0.size} values (finite: {bool(np.isfinite(x0).all())}), "
                      f"this transcription has {built.nx}; cold (IK) guess used")
    return x0, ""


def _guesses(built: Transcription, rt, x_warm):
    """The warm start (if any), then the deterministic IK guesses: (label, x0) lazily."""
    if x_warm is not None:
        yield "warm:x_opt", x_warm
    for x0 in built.initial_guess(rt):
        yield "ik", x0


def slot_solver_of(key: str, on_build: Callable[[float], None] | None = None, ends: tuple[str, ...] = SURFACE_ENDS):
    """For limit_checks "adaptive": n → the compiled check-slot solver with n slots (liftsim.refine)
    that carries the clearance rows of the surfaces `ends` (a task's clearance.obstacle_ends),
    built on first use (`on_build` gets its build time); None for any other structure."""
    if parse_structure_key(_split_capacity(key)[0])[3] != ("adaptive",):
        return None

    def slot_solver(n_slots: int, retry: bool = False) -> Transcription:
        t_build = time.perf_counter()
        b, reused = get_solver(_slots_key(key, n_slots, retry, ends))
        if not reused and on_build is not None:
            on_build(time.perf_counter() - t_build)
        return b

    return slot_solver


def solve_guesses(built: Transcription, rt, x_warm=None, multistart: int = 1, progress=None,
                  slot_solver: Callable[[int], Transcription] | None = None,
                  ik_fallback: bool = True, max_iter: int | None = None,
                  warm_max_iter: int | None = None) -> dict[str, Any]:
    """The solves of one task: the warm start (if any), then the deterministic IK guesses, each
    only after the previous failed (or the first `multistart` of them all); for limit_checks
    "adaptive" (`slot_solver` given), constraint generation after each converged solve. Returns
    the best run (converged first, then lowest objective: x, f, label, success, status,
    iterations, refinement), every attempt, and the solve and guess times. `ik_fallback` False:
    the warm start alone (a continuation step, liftsim.continuation); `max_iter`: each Ipopt solve
    (the first and every limit-check round) stops unconverged after that many iterations;
    `warm_max_iter`: the warm start's first solve alone does. The run's `near` lists, per
    attempt, its final design vector, objective and whether it converged at the time sequences
    (its limits then broken only between them): where the collocation fallback starts from
    (liftsim.continuation `nearest`)."""
    bounds = built.bounds(rt)
    attempts = []
    total_solve = 0.0
    guess_time = 0.0
    guesses = _guesses(built, rt, x_warm)
    best = None
    near = []
    n_tries = max(MAX_ATTEMPTS, multistart) + (x_warm is not None) if ik_fallback or x_warm is None else 1
    run = _run if max_iter is None else functools.partial(_run, max_iter=max_iter)
    for i in range(n_tries):
        t_guess = time.perf_counter()
        label, x0 = next(guesses, (None, None))
        guess_time += time.perf_counter() - t_guess
        if x0 is None:
            break
        first = run if label != "warm:x_opt" or warm_max_iter is None else functools.partial(_run, max_iter=warm_max_iter)
        sol_i, stats_i, dt = first(built, x0, rt.P, bounds, progress)
        total_solve += dt
        out = {"x": np.asarray(sol_i["x"]).ravel(), "f": float(sol_i["f"]), "label": label,
               "success": bool(stats_i["success"]), "status": stats_i["return_status"],
               "iterations": int(stats_i["iter_count"]), "refinement": None}
        if slot_solver is not None and out["success"]:  # limit_checks "adaptive" (liftsim.refine)
            sizes = refine.CAPACITY_SLOT_SIZES if rt.strength_held else refine.SLOT_SIZES
            out["x"], out["refinement"], out["success"] = refine.hold_everywhere(run, built, slot_solver, sol_i, rt,
                                                                                 progress, sizes, max_iter is None)
            rounds = out["refinement"]["rounds"]
            out["f"] = out["refinement"]["objective"]
            total_solve += sum(r["solve_time_s"] for r in rounds)
            out["iterations"] += sum(r["iterations"] for r in rounds)
            if rounds:
                out["status"] = rounds[-1]["status"]
            if not out["success"]:
                out["status"] = "Limits_Not_Held_Between_Sequences"
        near.append({"x": out["x"], "f": out["f"], "at_nodes": out["refinement"] is not None})
        attempts.append({"guess": i, "initial_guess": label, "status": out["status"],
                         "iterations": out["iterations"], "success": out["success"], "objective": out["f"],
                         **({"refinement_rounds": len(out["refinement"]["rounds"])} if out["refinement"] else {})})
        if best is None or (out["success"] and (not best["success"] or out["f"] < best["f"])):
            best = out
        if best["success"] and i + 1 >= multistart:
            break
    return {"best": best, "attempts": attempts, "solve_time_s": total_solve, "guess_time_s": guess_time, "near": near}


def solve_task(task, progress: Callable[[dict], None] | None = None, multistart: int = 1,
               initial_guess: dict | None = None, try_harder: bool = True, capacity: str | None = None,
               warm_max_iter: int | None = None, ik_fallback: bool = True) -> dict[str, Any]:
    """Solve one task; raises TaskUnreachable before any solve, SolveFailed(reason, result).

    Observed postures (task `postures`) are observations (problem/observed.py): the task is
    solved with each observed angle held within the narrowest band of `band_stages` around its
    projection that gives a solution, the tolerance alone last; the result's
    `postures_adjusted` says what was moved. Should none of them give one, the task is solved
    without its postures (`postures_adjusted.matched` false): a lift that can be predicted does
    not fail on what was observed of it. Otherwise as `solve_with_band`.

    `capacity`: the task's field `capacity` (None, the default) or a value that replaces it, so
    the result's `task` names the capacity it was solved with. `warm_max_iter`: the warm start
    (`initial_guess`) stops unconverged after that many iterations, and the IK guesses follow
    (`ik_fallback` False: they do not)."""
    task = parse_task(task)
    if capacity is not None and capacity != task.capacity:
        task = parse_task({**task.model_dump(mode="json"), "capacity": capacity})
    capacity = task.capacity
    stages, observed = band_stages(task), bool(observations(task))
    check_reach(task)
    solved, hands = moved_targets(task, task_body(task)) if observed else (task, {})
    for k, band in enumerate(stages):
        last = k + 1 == len(stages)
        try:
            result = solve_with_band(solved, band, progress, multistart, initial_guess, explain=last and not observed,
                                     observed_as=task, hands_moved_cm=hands,
                                     try_harder=try_harder and last and not observed, capacity=capacity,
                                     warm_max_iter=warm_max_iter, ik_fallback=ik_fallback)
        except SolveFailed:
            if last and not observed:
                raise
            continue
        result["task"] = _as_asked(task, result)  # postures_adjusted says what moved
        return result
    # every band failed: the prediction without the observations, saying so
    result = solve_with_band(task.model_copy(update={"postures": None}), None, progress, multistart, initial_guess,
                             try_harder=try_harder, capacity=capacity, warm_max_iter=warm_max_iter,
                             ik_fallback=ik_fallback)
    result["task"] = _as_asked(task, result)
    rt = resolve(task)
    q = {o.label: np.asarray(_angles_at(result, o.t_s)) for o in observations(task)}
    result["postures_adjusted"] = adjusted(task, rt.body, q, None, matched=False)
    result["solver"]["postures_note"] = (
        "no motion was found that holds the observed postures within their tolerance "
        f"({task.postures.tolerance_deg:g}°); this is the prediction without them")
    return result


def _as_asked(task, result: dict) -> dict:
    """The task as asked, with the transcription it was solved by when the collocation grid
    solved it (solver.transcription_fallback)."""
    asked = task.model_dump(mode="json")
    fallback = result["solver"].get("transcription_fallback")
    if fallback:
        asked["transcription"] = fallback["to"]
    return asked


def _angles_at(result: dict, t_s: float) -> list[float]:
    """Joint angles (deg, JOINTS order) of a result's dense trajectory at t_s (linear between samples)."""
    t = np.asarray(result["trajectory"]["t"], dtype=float)
    return [float(np.interp(t_s, t, result["trajectory"]["joint_angles_deg"][j])) for j in con.JOINTS]


def solve_with_band(task, band_deg: float | None, progress: Callable[[dict], None] | None = None,
                    multistart: int = 1, initial_guess: dict | None = None, explain: bool = True,
                    observed_as=None, hands_moved_cm: dict[str, float] | None = None,
                    try_harder: bool = True, capacity: str = "read", warm_max_iter: int | None = None,
                    ik_fallback: bool = True) -> dict[str, Any]:
    """Solve one task with its observed angles held within `band_deg` of their projections
    (None: within the tolerance; problem/resolved.resolve); raises SolveFailed(reason, result),
    whose reason says, with `explain`, whether the task solves with the centre of pressure free.
    `observed_as`: the task as asked, before its wrist targets were moved by `hands_moved_cm`
    (problem/observed.moved_targets), for `postures_adjusted`.

    Deterministic: the first initial guess is inverse kinematics of the start/end postures;
    fallback guesses are tried only after a failure. With `multistart` = k > 1, the first k
    deterministic guesses are all solved and the converged solution of lowest objective kept.

    `initial_guess`: a previous result (e.g. a neighbouring sweep point) of the same structure
    key; its `solver.x_opt` is the first guess (warm start) and the IK guesses follow only if
    that solve fails. A result of another structure (or without x_opt) is not used: the cold
    guess is, and `solver.initial_guess_note` says why. `solver.initial_guess` names the guess
    of the returned solution ("ik" or "warm:x_opt"). Same task + same guess → same result.

    Every solve ends with `solver.outcome` (docs/workplace.md, "Outcomes"): "solved";
    "impossible" when a static bound that needs no motion fails (problem/static_bound.py), with
    `solver.reason`; else, when no guess converges (`try_harder`: after continuation from a
    slower and a lighter neighbour, then on the direct-collocation grid, liftsim.continuation),
    "not_found". Both failures raise SolveFailed carrying the result.

    `capacity` "held" (problem/capacity.py): passive tissue in the dynamics and the subject's
    strength held; a task beyond it is solved with the strength relaxed (liftsim.capacity_search)
    and `solver.capacity` and `analysis.strength_needed` say by how much."""
    rt = resolve(task, band_deg, capacity)  # body, limits, ranges, parameters, objective: derived here, once
    task, spec = rt.task, rt.spec
    progress = _counting(progress)
    key = structure_key(task) + (f"/{CAPACITY_SUFFIX}" if rt.strength_held else "")
    t_build = time.perf_counter()
    built, reused = get_solver(key)
    build_time_s = 0.0 if reused else time.perf_counter() - t_build
    slot_builds: list[float] = []
    ends = obstacle_ends(rt.P)  # the surfaces whose clearance rows the check slots carry
    slot_solver = slot_solver_of(key, slot_builds.append, ends)
    x_warm, guess_note = warm_guess(initial_guess, key, built)
    relaxed = None
    if capacity == "held" and rt.strength_held:
        read_key = structure_key(task)
        read = (get_solver(read_key)[0], slot_solver_of(read_key, slot_builds.append, ends))
        from liftsim.capacity_search import held_run

        run, rt = held_run(solve_guesses, built, rt, resolve(task, band_deg), read, x_warm, multistart, progress,
                           slot_solver)
    else:
        run = solve_guesses(built, rt, x_warm, multistart, progress, slot_solver, ik_fallback=ik_fallback,
                            warm_max_iter=warm_max_iter)
    if rt.strength_held and np.isfinite(rt.strength_factor) and not run["best"]["success"]:
        from liftsim.capacity_search import relax

        def once(r, xw):
            return solve_guesses(built, r, xw, 1, progress, slot_solver, ik_fallback=xw is None)

        attempts0 = run["attempts"]
        run, rt, relaxed = relax(once, built, rt, run)
        run["attempts"] = attempts0 + run["attempts"]
    bound_reason, bounds, continuation, x_near = None, None, None, None
    grids: list[dict] = []  # the collocation grids tried and not taken, over both passes
    if not run["best"]["success"] and try_harder:
        from liftsim.problem.static_bound import impossible_reason
        from liftsim.continuation import continue_from_neighbours, nearest, on_collocation_grid

        bound_reason, bounds = impossible_reason(rt)
        if bound_reason is None:  # the grid from the nearest motion first: a few dozen iterations when it converges
            x_near = nearest(run)
            on_grid = on_collocation_grid(task, solve_task, progress, _motion(built, x_near, rt), warm_only=True,
                                          tried=grids)
            if on_grid is not None:
                return _grid_answer(on_grid, run["attempts"], None, run["solve_time_s"])
            run, continuation = continue_from_neighbours(run, built, rt, progress, slot_solver)
    best, attempts, total_solve, guess_time = run["best"], run["attempts"], run["solve_time_s"], run["guess_time_s"]
    build_time_s += sum(slot_builds)
    x_opt, refinement = best["x"], best["refinement"]
    solver_info = {
        "success": best["success"],
        "status": best["status"],
        "iterations": sum(a["iterations"] for a in attempts),
        "solve_time_s": total_solve,
        "initial_guess_time_s": guess_time,
        "build_time_s": build_time_s,
        "build_time_of_cached_solver_s": built.build_time_s,
        "solver_reused": reused,
        "structure_key": key,
        "objective": best["f"],
        "objective_name": spec.name,
        "objective_weights": spec.reported_weights(),
        "secondary_term": spec.secondary_term,
        "n_variables": built.nx,
        "n_constraints": built.ng,
        "attempts": attempts,
        "multistart": multistart,
        "linear_solver": "mumps",
        "initial_guess": best["label"],
        "limit_checks": getattr(task.transcription, "limit_checks", "nodes+midpoints"),  # collocation: both
        "x_opt": [float(v) for v in x_opt],  # the raw design vector: a warm start for neighbours
        "outcome": "solved" if best["success"] else "impossible" if bound_reason else "not_found",
    }
    if rt.strength_held:
        solver_info["capacity"] = {"mode": capacity,
                                   "strength_factor": rt.strength_factor if np.isfinite(rt.strength_factor) else None,
                                   "relaxed": capacity == "held" and rt.strength_factor > 1.0,
                                   **({"search": relaxed} if relaxed is not None else {})}
    if spec.name == "calibration":  # which calibration, and how well it predicted the people it was not fitted on
        solver_info["calibration"] = task.objective.used.model_dump(exclude={"weights"})
    if guess_note:
        solver_info["initial_guess_note"] = guess_note
    if refinement is not None:
        solver_info["refinement"] = refinement
    if continuation is not None:
        solver_info["continuation"] = continuation
    if bounds is not None:
        solver_info["static_bounds"] = bounds
    if not best["success"] and try_harder and bound_reason is None:
        from liftsim.continuation import nearest, on_collocation_grid

        x_then = nearest(run)  # a continuation's warm start may have come nearer; the same point failed
        on_grid = on_collocation_grid(task, solve_task, progress,
                                      None if x_then is x_near else _motion(built, x_then, rt), tried=grids)
        if on_grid is not None:
            return _grid_answer(on_grid, attempts, continuation, total_solve)
        if grids:  # no grid gave a motion either: what they spent is part of this failure
            solver_info["grids_tried"] = grids
    result = build_result(rt, built, x_opt, solver_info)
    if observations(task):
        q = np.degrees(built.dense(x_opt, rt.P, [o.t_s for o in observations(task)])[0])
        result["postures_adjusted"] = adjusted(observed_as or task, rt.body,
                                               dict(zip((o.label for o in observations(task)), q)), band_deg,
                                               hands_moved_cm=hands_moved_cm)
    if best["success"]:
        result["analysis"] = analyse(result)
        if rt.strength_held:
            from liftsim.capacity_search import motion_need

            result["analysis"]["strength_needed"] = {**motion_need(built, x_opt, rt),
                                                     "held_factor": solver_info["capacity"]["strength_factor"],
                                                     "relaxed": solver_info["capacity"]["relaxed"]}
            from liftsim.analysis.overall import overall

            result["analysis"]["overall"] = overall(result["analysis"], result["solver"])
        return result
    # where a free motion's centre of pressure goes: one more solve, not for a bounded search's re-solves
    free_words = unbalanced_without(task, solve_task) if explain and try_harder and bound_reason is None else ""
    if bound_reason is not None:
        reason = (f"impossible: {bound_reason}. (The solver: {solver_info['status']} after "
                  f"{solver_info['iterations']} iterations{worst_violations(result)}.)")
    elif refinement is not None and best["status"] == "Limits_Not_Held_Between_Sequences":
        reason = ("no motion found: limits cannot be held between the time sequences: "
                  + (refine.describe(refinement["worst_remaining"], rt.body) or "a re-solve failed")
                  + f" (after {refine.rounds_done(refinement['rounds'])} constraint-generation rounds)" + free_words)
    else:
        reason = (f"no motion found: solver failed: {solver_info['status']} after {solver_info['iterations']} "
                  f"iterations{worst_violations(result)}{strength_shortfall(result)}" + free_words)
    result["solver"]["reason"] = reason
    result["analysis"] = analyse(result)
    raise SolveFailed(reason, result)


def _motion(built: Transcription, x, rt) -> Callable | None:
    """A design vector of `built` as motion(t) → (q, q̇, q̈) (None for None)."""
    return None if x is None else (lambda t: built.dense(x, rt.P, t))


def _grid_answer(on_grid: dict, attempts: list, continuation: dict | None, solve_time_s: float) -> dict:
    """The collocation grid's result, with what the paper transcription tried before it."""
    on_grid["solver"].update(paper_attempts=attempts, continuation=continuation,
                             paper_iterations=sum(a["iterations"] for a in attempts), paper_solve_time_s=solve_time_s)
    return on_grid


def _counting(progress: Callable[[dict], None] | None) -> Callable[[dict], None] | None:
    """Progress with one iteration count over every Ipopt run of a solve (fallback guesses and
    constraint-generation rounds restart Ipopt's own count)."""
    if progress is None:
        return None
    count = iter(range(10**9))
    return lambda info: progress({**info, "iteration": next(count)})
