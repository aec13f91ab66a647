"""The outer loop of calibration: Nelder–Mead over the free log10-weights, whatever evaluates
the loss (fit.py: the trials in this process or a pool of processes; worker/calibration.py:
inner-solve jobs on the queue). One loop for both, so a calibration run as a job tries the same
weights in the same order as `calibrate()` whenever its evaluations return the same errors.
No solver here: the worker's parent process runs this loop without loading CasADi.
"""

from __future__ import annotations

import time
from typing import Any, Callable, Sequence

import numpy as np
from scipy.optimize import minimize

FAIL_LOSS_DEG = 90.0
# A trial's loss: its mean segment-angle RMSE over the lift plus this weight times the RMS of its
# segment-angle errors at placement (the last sample). The placement posture is one sample of the
# 101 the RMSE averages, yet the verdicts at the destination (compression, NIOSH) stand on it;
# with the RMSE alone the fit trades it away (docs/measurements.md, "Calibration").
END_POSTURE_WEIGHT = 0.5
FREE = ("ankle_torque", "joint_acceleration", "neutral_posture")
FIXED = {"dynamic_effort": 1.0}
# start: the seed preset's objective relative to its effort weight (ankle 1 : effort 0.1 :
# acceleration 1e-4 → 10 : 1 : 1e-3) with a small posture weight; the placement and limit
# terms at 2 and 0.3 (the human_lift preset had placement 2 until its weights were chosen by
# bench/study_default_fit.py; the start stays, so that the stored fit is reproduced)
START_LOG10 = {"ankle_torque": 1.0, "joint_acceleration": -3.0, "neutral_posture": -3.0,
               "placement_posture": 0.3, "joint_limits": -0.5}
LOG10_BOUNDS = {"ankle_torque": (-4.0, 2.0), "joint_acceleration": (-7.0, 0.0), "neutral_posture": (-6.0, 1.0),
                "dynamic_effort": (-4.0, 2.0)}
DEFAULT_LOG10_BOUNDS = (-6.0, 2.0)  # a term of objectives.TERMS without its own entry above

Errors = dict[str, dict[str, Any]]  # trial name -> trial_error entry (calibrate/inner.py)


def weights_of(theta: Sequence[float], free: Sequence[str], fixed: dict[str, float]) -> dict[str, float]:
    return {**fixed, **{k: float(10.0 ** v) for k, v in zip(free, theta)}}


def trial_loss(e: dict[str, Any]) -> float:
    """One trial's loss (degrees): FAIL_LOSS_DEG where its solve failed."""
    if e["failed"]:
        return FAIL_LOSS_DEG
    return e["mean_deg"] + END_POSTURE_WEIGHT * e.get("end_deg", 0.0)


def loss_of(errors: Errors) -> float:
    return float(np.mean([trial_loss(e) for e in errors.values()]))


def search(evaluate: Callable[[dict[str, float]], Errors], names: Sequence[str], free: Sequence[str] = FREE,
           fixed: dict[str, float] | None = None, start_log10: dict[str, float] | None = None, max_evals: int = 40,
           step_log10: float = 1.0, tol_deg: float = 0.05,
           progress: Callable[[dict], None] | None = None) -> dict[str, Any]:
    """Fit the free log10-weights; `evaluate(weights)` gives every trial's error (its names are
    `names`). Returns the weights, the fit, its history, the trials that failed and the errors
    at the best weights; `progress` gets, after every evaluation: evaluations done, the best
    loss so far and its weights, the failed trials and the time left (at most max_evals − done
    more evaluations)."""
    fixed = dict(FIXED if fixed is None else fixed)
    start = {**START_LOG10, **(start_log10 or {})}
    x0 = np.array([start[k] for k in free])
    simplex = np.vstack([x0] + [x0 + step_log10 * np.eye(len(free))[i] for i in range(len(free))])
    bounds = [LOG10_BOUNDS.get(k, DEFAULT_LOG10_BOUNDS) for k in free]
    history: list[dict[str, Any]] = []
    best: dict[str, Any] = {}
    t0 = time.perf_counter()

    def f(theta):
        errs = evaluate(weights_of(theta, free, fixed))
        v = loss_of(errs)
        failed = {k: e["status"] for k, e in errs.items() if e["failed"]}
        history.append({"log10_weights": [float(t) for t in theta], "loss_deg": v, "failed": failed})
        if not best or v < best["loss_deg"]:
            best.update(loss_deg=v, errors=errs, index=len(history) - 1)
        if progress is not None:
            done, elapsed = len(history), time.perf_counter() - t0
            progress({"evaluation": done, "max_evals": max_evals, "loss_deg": v, "best_loss_deg": best["loss_deg"],
                      "best_weights": weights_of(history[best["index"]]["log10_weights"], free, fixed),
                      "failed": sorted(failed), "elapsed_s": elapsed,
                      "eta_s": elapsed / done * max(0, max_evals - done)})
        return v

    res = minimize(f, x0, method="Nelder-Mead", bounds=bounds,
                   options={"initial_simplex": simplex, "maxfev": max_evals, "xatol": 0.02, "fatol": tol_deg})
    best_i = best["index"]  # the first evaluation of the lowest loss
    best_theta = history[best_i]["log10_weights"]
    per_trial: dict[str, int] = {}
    for h in history:
        for k in h["failed"]:
            per_trial[k] = per_trial.get(k, 0) + 1
    return {"weights": weights_of(best_theta, free, fixed), "log10_weights": dict(zip(free, best_theta)),
            "fixed": fixed, "loss_deg": history[best_i]["loss_deg"], "start_loss_deg": history[0]["loss_deg"],
            "evaluations": len(history), "history": history, "errors_at_best": best["errors"],
            "failures": {"failed_at_best": history[best_i]["failed"], "per_trial": per_trial,
                         "evaluations_with_failures": sum(bool(h["failed"]) for h in history),
                         "penalty_deg": FAIL_LOSS_DEG},
            "optimiser": {"method": "Nelder-Mead", "on": "log10 weights", "max_evals": max_evals,
                          "message": str(res.message)},
            "fitted_on": list(names)}
