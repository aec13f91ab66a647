"""The inner problem of calibration: the prediction of one measured lift's task for given
objective weights, and its segment-angle error against the measurement.

The solve is `liftsim.solve.solve_task`'s path without the result assembly and the analysis
(neither enters the loss): the task with `"objective": {"weights": ...}` resolved as solve_task
resolves it, the same compiled solver (structure key of the task), and the same guesses and
fallbacks (`solve.solve_guesses`: the warm start, here the previous solution of the same trial,
then the deterministic IK guesses, each only after a failure; constraint generation for
limit_checks "adaptive"). So a trial that solve_task solves at given weights also solves here.
The loss is the one of `liftsim.measure.compare`: segment-angle RMSE over the lift phase on
normalised time (the result's 121 samples resampled on 101).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from liftsim import solve
from liftsim.measure.compare import N_COMPARE, measured_angles, normalised
from liftsim.measure.format import SEGMENTS, MeasuredLift
from liftsim.measure.motion import segment_angles_from_q
from liftsim.measure.task import extract_task, lift_phase
from liftsim.problem.resolved import resolve
from liftsim.result import N_SAMPLES


def subject_of(m: MeasuredLift) -> str:
    """A subject id from what a measured lift says of its subject (the format has no id field):
    stature, mass and sex, so the trials of one person share it; "" when it says nothing."""
    s = m.subject
    if s.stature_m is None and s.mass_kg is None:
        return ""
    return f"{s.stature_m} m, {s.mass_kg} kg, {s.sex or 'sex not given'}"


@dataclass
class Trial:
    """One measured lift: its task, its measured segment angles (degrees, (101, 5)) and its
    subject (folds leave one subject out; "" counts each trial as its own subject)."""

    name: str
    task: dict[str, Any]
    measured_phi_deg: np.ndarray
    subject: str = ""
    x_warm: np.ndarray | None = field(default=None, repr=False)
    n_solves: int = 0
    n_cold: int = 0

    @classmethod
    def from_measurement(cls, name: str, m: MeasuredLift, subject: str | None = None,
                         **task_overrides: Any) -> "Trial":
        ph = lift_phase(m)
        _, phi = measured_angles(m, ph, N_COMPARE)
        return cls(name, extract_task(m, ph, **task_overrides), np.stack([phi[s] for s in SEGMENTS], axis=1),
                   subject_of(m) if subject is None else subject)

    def fresh(self) -> "Trial":
        """The same trial without warm start or counters (a fold starts cold)."""
        return Trial(self.name, self.task, self.measured_phi_deg, self.subject)

    @property
    def subject_id(self) -> str:
        return self.subject or self.name


class Prediction(NamedTuple):
    phi_deg: np.ndarray | None  # segment angles of the prediction, (101, 5), None when it failed
    success: bool  # converged and limits held
    status: str  # the solver's status of the returned solve (why it failed, if it did)


def predict(trial: Trial, weights: dict[str, float]) -> Prediction:
    """The prediction of `trial` under objective `weights` (keys of objectives.TERMS)."""
    rt = resolve({**trial.task, "objective": {"weights": dict(weights)}})
    key = solve.structure_key(rt.task)
    built, _ = solve.get_solver(key)
    run = solve.solve_guesses(built, rt, trial.x_warm, slot_solver=solve.slot_solver_of(key))
    trial.n_solves += len(run["attempts"])
    trial.n_cold += sum(a["initial_guess"] != "warm:x_opt" for a in run["attempts"])
    best = run["best"]
    if not best["success"]:
        return Prediction(None, False, best["status"])
    trial.x_warm = best["x"]
    t = np.linspace(0.0, rt.duration, N_SAMPLES)
    q, _, _ = built.dense(best["x"], rt.P, t)
    return Prediction(np.degrees(normalised(t, segment_angles_from_q(q), N_COMPARE)), True, best["status"])


def trial_error(trial: Trial, weights: dict[str, float]) -> dict[str, Any]:
    """Per-segment RMSE (degrees) and its mean; or, where the solve fails, its status."""
    p = predict(trial, weights)
    if not p.success:
        return {"failed": True, "status": p.status}
    r = segment_rmse_deg(p.phi_deg, trial.measured_phi_deg)
    return {"failed": False, "per_segment_deg": dict(zip(SEGMENTS, map(float, r))), "mean_deg": float(r.mean())}


def segment_rmse_deg(pred_deg: np.ndarray, meas_deg: np.ndarray) -> np.ndarray:
    """Per-segment RMSE (5,), as measure.compare.series_errors."""
    return np.sqrt(np.mean((pred_deg - meas_deg) ** 2, axis=0))
