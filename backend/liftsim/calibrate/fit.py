"""Inverse optimal control: fit the weights of the objective basis to measured lifts.

Basis (problem/objectives.py TERMS): the seed's ankle-torque term (seed eq. (14)), dynamic
effort (Xiang et al. 2010), joint acceleration (the smoothness term of the inverse-optimal-
control literature on planar lifting and reaching, e.g. Berret et al. 2011, PLoS Comput Biol
7:e1002183) and the deviation from the neutral posture (Marler et al. 2005, SAE 2005-01-2680).
A common factor of all weights changes no minimiser, so one weight is held at 1 (`fixed`,
dynamic effort) and the others are fitted as log10-weights.

Outer loss: the mean over the fitted trials of the mean segment-angle RMSE (measure/compare.py,
degrees). A trial whose inner solve fails (no convergence after every guess, or limits not
held) counts FAIL_LOSS_DEG, so the optimiser moves away from such weights; the fit reports it
by name, per evaluation and in total (`failures`), never folded silently into the loss.
Outer optimiser: Nelder–Mead (scipy) on the log10-weights, bounded. The loss is the value of a
bilevel problem whose inner solution jumps where the active constraints change, where
constraint generation adds check times, and where a warm start lands in another local minimum;
its gradient (by implicit differentiation of the inner KKT system) exists only
piecewise. A simplex method needs no gradient and, with 3 parameters, a few tens of
inner solves per trial (each warm-started from that trial's previous solution: liftsim.
calibrate.inner). A loss evaluation solves its trials in `workers` processes
(calibrate/pool.py), and folds run in parallel processes too; either gives the serial fit's
history exactly.

Folds (`folds_of`) leave one subject out; where all trials are of one subject (the three
Millard stoops), one trial out.
"""

from __future__ import annotations

import multiprocessing as mp
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable, Sequence

import numpy as np
from scipy.optimize import minimize

from liftsim.calibrate.inner import Trial, trial_error
from liftsim.calibrate.pool import SerialTrials, trial_pool

FAIL_LOSS_DEG = 90.0
FREE = ("ankle_torque", "joint_acceleration", "neutral_posture")
FIXED = {"dynamic_effort": 1.0}
# start: today's default objective relative to its effort weight (ankle 1 : effort 0.1 :
# acceleration 1e-4 → 10 : 1 : 1e-3) with a small posture weight
START_LOG10 = {"ankle_torque": 1.0, "joint_acceleration": -3.0, "neutral_posture": -3.0}
LOG10_BOUNDS = {"ankle_torque": (-4.0, 2.0), "joint_acceleration": (-7.0, 0.0), "neutral_posture": (-6.0, 1.0),
                "dynamic_effort": (-4.0, 2.0)}
DEFAULT_LOG10_BOUNDS = (-6.0, 2.0)  # a term of objectives.TERMS without its own entry above


def weights_of(theta: Sequence[float], free: Sequence[str], fixed: dict[str, float]) -> dict[str, float]:
    return {**fixed, **{k: float(10.0 ** v) for k, v in zip(free, theta)}}


def trial_errors(trials: Sequence[Trial], weights: dict[str, float]) -> dict[str, Any]:
    """Per trial: per-segment RMSE (degrees) and its mean; or failed and the solver's status."""
    return {tr.name: trial_error(tr, weights) for tr in trials}


def loss_of(errors: dict[str, dict[str, Any]]) -> float:
    return float(np.mean([FAIL_LOSS_DEG if e["failed"] else e["mean_deg"] for e in errors.values()]))


def loss(trials: Sequence[Trial], weights: dict[str, float]) -> float:
    return loss_of(trial_errors(trials, weights))


def calibrate(trials: Sequence[Trial], free: Sequence[str] = FREE, fixed: dict[str, float] | None = None,
              start_log10: dict[str, float] | None = None, max_evals: int = 40, step_log10: float = 1.0,
              tol_deg: float = 0.05, workers: int = 1,
              progress: Callable[[dict], None] | None = None) -> dict[str, Any]:
    """Fit the free log10-weights on `trials`; returns the weights, the fit, its history, the
    trials that failed and what it cost. `workers` > 1 solves each evaluation's trials in that
    many processes; `progress` gets, after every evaluation: evaluations done, the best loss so
    far, the failed trials and the time left (at most max_evals − done more evaluations)."""
    if len({t.name for t in trials}) != len(trials):
        raise ValueError("calibrate: trial names must be unique")
    fixed = dict(FIXED if fixed is None else fixed)
    start = {**START_LOG10, **(start_log10 or {})}
    x0 = np.array([start[k] for k in free])
    simplex = np.vstack([x0] + [x0 + step_log10 * np.eye(len(free))[i] for i in range(len(free))])
    bounds = [LOG10_BOUNDS.get(k, DEFAULT_LOG10_BOUNDS) for k in free]
    history: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    with trial_pool(trials, workers) as pool:
        def f(theta):
            errs = pool.errors(weights_of(theta, free, fixed))
            v = loss_of(errs)
            failed = {k: e["status"] for k, e in errs.items() if e["failed"]}
            history.append({"log10_weights": [float(t) for t in theta], "loss_deg": v, "failed": failed})
            if progress is not None:
                done, elapsed = len(history), time.perf_counter() - t0
                progress({"evaluation": done, "max_evals": max_evals, "loss_deg": v,
                          "best_loss_deg": min(h["loss_deg"] for h in history), "failed": sorted(failed),
                          "elapsed_s": elapsed, "eta_s": elapsed / done * max(0, max_evals - done)})
            return v

        res = minimize(f, x0, method="Nelder-Mead", bounds=bounds,
                       options={"initial_simplex": simplex, "maxfev": max_evals, "xatol": 0.02, "fatol": tol_deg})
        n_solves, n_cold = pool.counts()
    wall = time.perf_counter() - t0
    best_i = min(range(len(history)), key=lambda i: history[i]["loss_deg"])
    best_theta = history[best_i]["log10_weights"]
    per_trial: dict[str, int] = {}
    for h in history:
        for k in h["failed"]:
            per_trial[k] = per_trial.get(k, 0) + 1
    return {"weights": weights_of(best_theta, free, fixed), "log10_weights": dict(zip(free, best_theta)),
            "fixed": fixed, "loss_deg": history[best_i]["loss_deg"], "start_loss_deg": history[0]["loss_deg"],
            "evaluations": len(history), "history": history,
            "failures": {"failed_at_best": history[best_i]["failed"], "per_trial": per_trial,
                         "evaluations_with_failures": sum(bool(h["failed"]) for h in history),
                         "penalty_deg": FAIL_LOSS_DEG},
            "inner_solves": n_solves, "cold_inner_solves": n_cold, "workers": workers,
            "wall_time_s": wall, "optimiser": {"method": "Nelder-Mead", "on": "log10 weights",
                                               "max_evals": max_evals, "message": str(res.message)},
            "fitted_on": [t.name for t in trials]}


def folds_of(trials: Sequence[Trial]) -> tuple[str, list[list[Trial]]]:
    """(scheme, the held-out trials of each fold): one subject out; one trial out where every
    trial is of the same subject."""
    subjects = list(dict.fromkeys(t.subject_id for t in trials))
    if len(subjects) > 1:
        return "leave one subject out", [[t for t in trials if t.subject_id == s] for s in subjects]
    return "leave one trial out", [[t] for t in trials]


def _fold(trials: Sequence[Trial], held: Sequence[str], scheme: str, kw: dict) -> dict[str, Any]:
    """One fold from cold: fit on the trials not in `held`, then the held-out errors."""
    train = [t.fresh() for t in trials if t.name not in held]
    fit = calibrate(train, **kw)
    test = SerialTrials([t.fresh() for t in trials if t.name in held])
    return {"scheme": scheme, "held_out": list(held), "held_out_subject": test.trials[0].subject_id, "fit": fit,
            "held_out_errors": test.errors(fit["weights"])}


def leave_one_out(trials: Sequence[Trial], workers: int = 1, **kw: Any) -> list[dict[str, Any]]:
    """Cross-validation folds (`folds_of`): each fits on the other trials (never on the held-out
    ones), then reports the held-out errors. Each fold starts from cold inner solves of its own;
    with `workers` > 1 the folds run in that many processes (each fold serial inside)."""
    scheme, held = folds_of(trials)
    names = [[t.name for t in h] for h in held]
    if workers <= 1 or len(held) <= 1:
        return [_fold(trials, h, scheme, kw) for h in names]
    with ProcessPoolExecutor(max_workers=min(workers, len(held)), mp_context=mp.get_context("spawn")) as ex:
        return list(ex.map(_fold, [list(trials)] * len(names), names, [scheme] * len(names), [kw] * len(names)))
