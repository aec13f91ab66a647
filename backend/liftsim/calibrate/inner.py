"""The inner problem of calibration: the prediction of one measured lift's task for given
objective weights, and its segment-angle error against the measurement.

The solve is `liftsim.solve.solve_task`'s path without the result assembly and the analysis
(neither enters the loss): the task with `"objective": {"weights": ...}` resolved as solve_task
resolves it, the same compiled solver (structure key of the task, so every trial of one
structure shares it in a process), constraint generation for limit_checks "adaptive".

Every trial is first solved at the default objective's weights (problem/default_weights.py) as
solve_task solves it: cold, the deterministic IK guesses after a failure. That solution
(`x_default`) anchors the trial. At other weights:
1. direct: one solve warm-started from the trial's previous solution (the previous evaluation's);
2. walk (a homotopy in the weights): where the direct solve fails, the log-weights are moved
   from the default's to the asked ones in WALK_STEPS equal steps, each solve warm-started from
   the step before, starting from `x_default`; a step that fails is halved (at most
   MAX_HALVINGS times). An objective is a weighted sum of terms, so a small step in the weights
   moves the minimiser a little (where it is regular) and the previous step's solution is a
   start inside its basin — the continuation idea of Allgower & Georg, "Introduction to
   Numerical Continuation Methods" (SIAM 2003), ch. 1;
3. cold: only where the walk fails too, the IK guesses of solve_task.
So a trial that solve_task solves at the default weights has a route to every weight the
search visits that the walk can reach; which route each prediction took is reported.
The loss is the one of `liftsim.measure.compare`: segment-angle RMSE over the lift phase on
normalised time (the result's 121 samples resampled on 101).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from liftsim import solve
from liftsim.calibrate.trials import Trial, subject_of
from liftsim.measure.compare import N_COMPARE, normalised
from liftsim.measure.format import SEGMENTS
from liftsim.measure.motion import segment_angles_from_q
from liftsim.problem.clearance import obstacle_ends
from liftsim.problem.default_weights import HUMAN_LIFT_WEIGHTS
from liftsim.problem.objectives import objective_spec
from liftsim.problem.resolved import resolve
from liftsim.result import N_SAMPLES

__all__ = ["Prediction", "Trial", "predict", "segment_rmse_deg", "solve_trial_job", "subject_of", "trial_error",
           "walk_weights"]

WALK_STEPS = 4
MAX_HALVINGS = 4


class Prediction(NamedTuple):
    phi_deg: np.ndarray | None  # segment angles of the prediction, (101, 5), None when it failed
    success: bool  # converged and limits held
    status: str  # the solver's status of the returned solve (why it failed, if it did)
    route: str = "direct"  # "default" | "direct" | "walk" | "cold" | "failed"
    walk_steps: int = 0  # the solves of the walk, where it was needed


def walk_weights(w0: dict[str, float], w1: dict[str, float], s: float) -> dict[str, float]:
    """The weights a fraction `s` of the way from w0 to w1: geometric where both are positive
    (a straight line in the log-weights the search moves in), linear where one is 0."""
    out = {}
    for k in dict.fromkeys([*w0, *w1]):
        a, b = float(w0.get(k, 0.0)), float(w1.get(k, 0.0))
        out[k] = a ** (1 - s) * b ** s if a > 0 and b > 0 else (1 - s) * a + s * b
    return out


def _solve(trial: Trial, weights: dict[str, float], x0, ik_fallback: bool):
    rt = resolve({**trial.task, "objective": {"weights": dict(weights)}})
    key = solve.structure_key(rt.task)
    built, _ = solve.get_solver(key)
    run = solve.solve_guesses(built, rt, x0, slot_solver=solve.slot_solver_of(key, ends=obstacle_ends(rt.P)),
                              ik_fallback=ik_fallback)
    trial.n_solves += len(run["attempts"])
    trial.n_cold += sum(a["initial_guess"] != "warm:x_opt" for a in run["attempts"])
    return rt, built, run["best"]


def _walk(trial: Trial, weights: dict[str, float]):
    """From the default's solution to `weights` (module docstring, 2.): the last solve and the
    number of solves, or None where a step still fails after MAX_HALVINGS halvings."""
    s, x, step, halvings, n = 0.0, trial.x_default, 1.0 / WALK_STEPS, 0, 0
    while True:
        s_next = min(1.0, s + step)
        rt, built, best = _solve(trial, walk_weights(HUMAN_LIFT_WEIGHTS, weights, s_next), x, False)
        n += 1
        if best["success"]:
            s, x = s_next, best["x"]
            if s >= 1.0:
                return rt, built, best, n
        elif halvings >= MAX_HALVINGS:
            return None, None, best, n
        else:
            step, halvings = step / 2, halvings + 1


def _phi_deg(rt, built, x) -> np.ndarray:
    t = np.linspace(0.0, rt.duration, N_SAMPLES)
    q, _, _ = built.dense(x, rt.P, t)
    return np.degrees(normalised(t, segment_angles_from_q(q), N_COMPARE))


def predict(trial: Trial, weights: dict[str, float]) -> Prediction:
    """The prediction of `trial` under objective `weights` (keys of objectives.TERMS), by the
    routes of the module docstring; the trial keeps its solutions for the next prediction."""
    at_default = objective_spec({"weights": dict(weights)}).weights == \
        objective_spec({"weights": HUMAN_LIFT_WEIGHTS}).weights
    if trial.x_default is None:
        rt, built, best = _solve(trial, HUMAN_LIFT_WEIGHTS, None, True)  # solve_task's path at the default
        if not best["success"]:
            return Prediction(None, False, f"not solved at the default weights either: {best['status']}", "failed")
        trial.x_default = best["x"]
        if trial.x_warm is None or at_default:
            trial.x_warm = best["x"]
        if at_default:
            return Prediction(_phi_deg(rt, built, best["x"]), True, best["status"], "default")
    rt, built, best = _solve(trial, weights, trial.x_warm if trial.x_warm is not None else trial.x_default, False)
    route, steps = "direct", 0
    if not best["success"]:
        rt, built, best, steps = _walk(trial, weights)
        route = "walk"
        if rt is not None:
            trial.n_walks += 1
        else:
            rt, built, best = _solve(trial, weights, None, True)
            route = "cold"
    if not best["success"]:
        return Prediction(None, False, best["status"], "failed", steps)
    trial.x_warm = best["x"]
    return Prediction(_phi_deg(rt, built, best["x"]), True, best["status"], route, steps)


def trial_error(trial: Trial, weights: dict[str, float]) -> dict[str, Any]:
    """Per-segment RMSE (degrees) and its mean, the RMS over the segments of the error at
    placement (`end_deg`, the last sample) and the route of the solve; or, where every route
    failed, the solver's status."""
    p = predict(trial, weights)
    if not p.success:
        return {"failed": True, "status": p.status, "route": p.route}
    r = segment_rmse_deg(p.phi_deg, trial.measured_phi_deg)
    end = p.phi_deg[-1] - np.asarray(trial.measured_phi_deg)[-1]
    return {"failed": False, "per_segment_deg": dict(zip(SEGMENTS, map(float, r))), "mean_deg": float(r.mean()),
            "end_deg": float(np.sqrt(np.mean(end**2))), "route": p.route, "walk_steps": p.walk_steps}


def segment_rmse_deg(pred_deg: np.ndarray, meas_deg: np.ndarray) -> np.ndarray:
    """Per-segment RMSE (5,), as measure.compare.series_errors."""
    return np.sqrt(np.mean((pred_deg - meas_deg) ** 2, axis=0))


def _as_list(x) -> list | None:
    return None if x is None else x.tolist()


def solve_trial_job(payload: dict[str, Any]) -> dict[str, Any]:
    """One inner solve of a calibration job (worker/calibration.py), in the solver child:
    payload {trial (Trial.as_json), weights, x_warm (the trial's previous solution or null),
    x_default (its solution at the default weights, or null)} → {error (trial_error's entry),
    x_warm, x_default (the trial's solutions after this solve), n_solves, n_cold, n_walks}. A
    trial that raises is reported as failed, as calibrate/pool.py reports it."""
    trial = Trial.from_json(payload["trial"], payload["x_warm"], payload.get("x_default"))
    try:
        error = trial_error(trial, payload["weights"])
    except Exception as exc:
        error = {"failed": True, "status": f"{type(exc).__name__}: {exc}", "route": "failed"}
    return {"error": error, "x_warm": _as_list(trial.x_warm), "x_default": _as_list(trial.x_default),
            "n_solves": trial.n_solves, "n_cold": trial.n_cold, "n_walks": trial.n_walks}
