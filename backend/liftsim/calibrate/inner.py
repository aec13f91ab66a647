"""The inner problem of calibration: the prediction of one measured lift's task for given
objective weights, and its segment-angle error against the measurement.

The solve is `liftsim.solve.solve_task`'s path without the result assembly and the analysis
(neither enters the loss): the same compiled solver (structure key of the task), the same
parameter vector, bounds and constraint generation (liftsim.refine, limit_checks "adaptive"),
warm-started from the previous solution of the same trial; the deterministic IK guesses follow
only if the warm solve fails. The loss is the one of `liftsim.measure.compare`: segment-angle
RMSE over the lift phase on normalised time (the result's 121 samples resampled on 101).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from liftsim import refine, solve
from liftsim.measure.compare import N_COMPARE, measured_angles, normalised
from liftsim.measure.format import SEGMENTS, MeasuredLift
from liftsim.measure.motion import segment_angles_from_q
from liftsim.measure.task import extract_task, lift_phase
from liftsim.problem import constraints as con
from liftsim.problem.objectives import TERMS, ObjectiveSpec
from liftsim.problem.resolved import resolve
from liftsim.problem.structure import parse_structure_key
from liftsim.result import N_SAMPLES


@dataclass
class Trial:
    """One measured lift: its task and its measured segment angles (degrees, (101, 5))."""

    name: str
    task: dict[str, Any]
    measured_phi_deg: np.ndarray
    x_warm: np.ndarray | None = field(default=None, repr=False)
    n_solves: int = 0
    n_cold: int = 0

    @classmethod
    def from_measurement(cls, name: str, m: MeasuredLift, **task_overrides: Any) -> "Trial":
        ph = lift_phase(m)
        _, phi = measured_angles(m, ph, N_COMPARE)
        return cls(name, extract_task(m, ph, **task_overrides), np.stack([phi[s] for s in SEGMENTS], axis=1))


def weights_spec(weights: dict[str, float]) -> ObjectiveSpec:
    """Every term's weight exactly as given (no secondary terms added)."""
    w = [float(weights.get(k, 0.0)) for k in TERMS]
    return ObjectiveSpec("weighted", w[0], w[1], w[2], False, {"kind": "none", "weight": 0.0, "terms": {}}, *w[3:])


def resolved_with(task: dict[str, Any], weights: dict[str, float]):
    """The task resolved once (problem/resolved.py), with these weights as its objective."""
    rt = resolve(task)
    spec = weights_spec(weights)
    return replace(rt, spec=spec, P=con.task_param_vector(rt.task, rt.body, spec.weights))


def predict(trial: Trial, weights: dict[str, float]) -> tuple[np.ndarray | None, bool]:
    """(segment angles of the prediction, degrees (101, 5), or None; converged and limits held)."""
    rt = resolved_with(trial.task, weights)
    key = solve.structure_key(rt.task)
    built, _ = solve.get_solver(key)
    bounds = built.bounds(rt)
    adaptive = parse_structure_key(key)[3] == ("adaptive",)
    guesses = ([trial.x_warm] if trial.x_warm is not None else []) + [None]
    for x0 in guesses:
        if x0 is None:
            x0 = next(iter(built.initial_guess(rt)))
            trial.n_cold += 1
        trial.n_solves += 1
        sol, stats, _ = solve._run(built, x0, rt.P, bounds, None)
        ok = bool(stats["success"])
        x = np.asarray(sol["x"]).ravel()
        if ok and adaptive:
            x, _, ok = refine.hold_everywhere(solve._run, lambda n: solve.get_solver(solve._slots_key(key, n))[0],
                                              sol, rt)
        if ok:
            trial.x_warm = x
            t = np.linspace(0.0, rt.duration, N_SAMPLES)
            q, _, _ = built.dense(x, rt.P, t)
            return np.degrees(normalised(t, segment_angles_from_q(q), N_COMPARE)), True
    return None, False


def segment_rmse_deg(pred_deg: np.ndarray, meas_deg: np.ndarray) -> np.ndarray:
    """Per-segment RMSE (5,), as measure.compare.series_errors."""
    return np.sqrt(np.mean((pred_deg - meas_deg) ** 2, axis=0))
