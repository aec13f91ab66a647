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

from typing import Any, NamedTuple

import numpy as np

from liftsim import solve
from liftsim.calibrate.trials import Trial, subject_of
from liftsim.measure.compare import N_COMPARE, normalised
from liftsim.measure.format import SEGMENTS
from liftsim.measure.motion import segment_angles_from_q
from liftsim.problem.resolved import resolve
from liftsim.result import N_SAMPLES

__all__ = ["Prediction", "Trial", "predict", "segment_rmse_deg", "solve_trial_job", "subject_of", "trial_error"]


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
    """Per-segment RMSE (degrees) and its mean, and the RMS over the segments of the error at
    placement (`end_deg`, the last sample); or, where the solve fails, its status."""
    p = predict(trial, weights)
    if not p.success:
        return {"failed": True, "status": p.status}
    r = segment_rmse_deg(p.phi_deg, trial.measured_phi_deg)
    end = p.phi_deg[-1] - np.asarray(trial.measured_phi_deg)[-1]
    return {"failed": False, "per_segment_deg": dict(zip(SEGMENTS, map(float, r))), "mean_deg": float(r.mean()),
            "end_deg": float(np.sqrt(np.mean(end**2)))}


def segment_rmse_deg(pred_deg: np.ndarray, meas_deg: np.ndarray) -> np.ndarray:
    """Per-segment RMSE (5,), as measure.compare.series_errors."""
    return np.sqrt(np.mean((pred_deg - meas_deg) ** 2, axis=0))


def solve_trial_job(payload: dict[str, Any]) -> dict[str, Any]:
    """One inner solve of a calibration job (worker/calibration.py), in the solver child:
    payload {trial (Trial.as_json), weights, x_warm (the trial's previous solution or null)} →
    {error (trial_error's entry), x_warm (the warm start of the trial's next solve: this solve's
    solution, or the one it was given where it failed), n_solves, n_cold}. A trial that raises is
    reported as failed, as calibrate/pool.py reports it."""
    trial = Trial.from_json(payload["trial"], payload["x_warm"])
    try:
        error = trial_error(trial, payload["weights"])
    except Exception as exc:
        error = {"failed": True, "status": f"{type(exc).__name__}: {exc}"}
    return {"error": error, "x_warm": None if trial.x_warm is None else trial.x_warm.tolist(),
            "n_solves": trial.n_solves, "n_cold": trial.n_cold}
