"""A predicted lift against a measured one of the same task.

Both are put on normalised time s = (t − t_start)/(t_end − t_start) in [0, 1] (N_COMPARE
samples, linear interpolation); the measured lift over its lift phase (measure/task.py).
Per joint angle q and per segment angle φ (conventions of model/kinematics.py):
- RMSE over s, and Pearson's correlation (None where either series is constant);
- start and end errors: predicted − measured at s = 0 and s = 1.
Where force-plate data exists, the measured centre of pressure (ankle frame) is set against the
predicted TMA (seed eq. (23)): in quasi-static lifting the COP follows the whole-body COM's
ground projection; they differ by the COM's acceleration, so this is a check, not an identity.
The measured lift's own verdicts come from `liftsim.analysis.analyse` of
`motion.measured_result` (inverse dynamics of the measured motion on the task's body); its
TMA and its dynamic COP (analysis.balance) are also set against the measured COP.
A lift phase of more than MAX_PHASE_SAMPLES samples is first resampled onto that many uniform
times (linear interpolation), so the verdicts' per-sample series, and the answer, stay bounded
whatever the recording's rate (a 45,000-row recording answers in the size of a 500-row one).
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from liftsim.analysis import analyse
from liftsim.measure.format import JOINTS, SEGMENTS, MeasuredLift
from liftsim.measure.motion import ankle_origin, joint_angles_rad, measured_result, segment_angles_from_q
from liftsim.measure.task import LiftPhase, lift_phase

N_COMPARE = 101
MAX_PHASE_SAMPLES = 501  # 500 Hz over a 1 s lift: finer than any lift's motion needs


def bounded_phase(m: MeasuredLift, phase: LiftPhase, n_max: int = MAX_PHASE_SAMPLES) -> tuple[MeasuredLift, LiftPhase]:
    """The lift phase alone on at most n_max uniform samples (unchanged when it has fewer)."""
    w = phase.window
    if w.stop - w.start <= n_max:
        return m, phase
    t = np.asarray(m.t_s, dtype=float)[w]
    grid = np.linspace(t[0], t[-1], n_max)

    def res(series):
        a = np.asarray(series, dtype=float)[w]
        return (np.interp(grid, t, a) if a.ndim == 1 else np.stack([np.interp(grid, t, a[:, k]) for k in range(a.shape[1])], 1)).tolist()

    update: dict[str, Any] = {"t_s": grid.tolist()}
    for field in ("points", "body_angle_deg", "joint_angles_deg", "reference_series"):
        if getattr(m, field) is not None:
            update[field] = {k: res(v) for k, v in getattr(m, field).items()}
    for field in ("box_com", "grf_N", "cop_x_m"):
        if getattr(m, field) is not None:
            update[field] = res(getattr(m, field))
    return m.model_copy(update=update), LiftPhase(0, n_max - 1, phase.t_start_s, phase.t_end_s, phase.traced)


def normalised(t: Sequence[float], y, n: int = N_COMPARE) -> np.ndarray:
    """y (len(t), ...) resampled on n points of normalised time."""
    t = np.asarray(t, dtype=float)
    s = (t - t[0]) / (t[-1] - t[0])
    y = np.asarray(y, dtype=float)
    grid = np.linspace(0.0, 1.0, n)
    if y.ndim == 1:
        return np.interp(grid, s, y)
    return np.stack([np.interp(grid, s, y[:, k]) for k in range(y.shape[1])], axis=1)


def _corr(a: np.ndarray, b: np.ndarray) -> float | None:
    if np.std(a) < 1e-12 or np.std(b) < 1e-12:
        return None
    return float(np.corrcoef(a, b)[0, 1])


def series_errors(pred: np.ndarray, meas: np.ndarray) -> dict[str, Any]:
    """Errors of two series already on the same normalised grid."""
    d = pred - meas
    return {"rmse": float(np.sqrt(np.mean(d ** 2))), "correlation": _corr(pred, meas),
            "start_error": float(d[0]), "end_error": float(d[-1]), "max_abs_error": float(np.abs(d).max())}


def angle_table(pred_deg: dict[str, np.ndarray], meas_deg: dict[str, np.ndarray], names: Sequence[str]) -> dict:
    rows = {k: series_errors(np.asarray(pred_deg[k]), np.asarray(meas_deg[k])) for k in names}
    return {"per_angle": rows, "mean_rmse_deg": float(np.mean([r["rmse"] for r in rows.values()]))}


def measured_angles(m: MeasuredLift, phase: LiftPhase, n: int = N_COMPARE) -> tuple[dict, dict]:
    """(joint angles, segment angles) of the measured lift phase on normalised time, degrees."""
    w = phase.window
    q = joint_angles_rad(m)[w]
    t = np.asarray(m.t_s)[w]
    qn = np.degrees(normalised(t, q, n))
    phin = np.degrees(normalised(t, segment_angles_from_q(q), n))
    return ({j: qn[:, i] for i, j in enumerate(JOINTS)}, {s: phin[:, i] for i, s in enumerate(SEGMENTS)})


def measured_points(m: MeasuredLift, phase: LiftPhase, n: int = N_COMPARE) -> dict | None:
    """Measured joint centres of the lift phase in the ankle frame, on normalised time (None
    without points): for drawing the measured figure beside the predicted one."""
    if m.points is None:
        return None
    w = phase.window
    origin = ankle_origin(m, w)
    t = np.asarray(m.t_s)[w]
    return {k: normalised(t, np.asarray(v, dtype=float)[w] - origin, n).tolist() for k, v in m.points.items()}


def predicted_angles(result: dict[str, Any], n: int = N_COMPARE) -> tuple[dict, dict]:
    tr = result["trajectory"]
    q = {j: normalised(tr["t"], tr["joint_angles_deg"][j], n) for j in JOINTS}
    phi = {s: normalised(tr["t"], tr["body_angle_deg"][s], n) for s in SEGMENTS}
    return q, phi


def cop_vs_tma(m: MeasuredLift, phase: LiftPhase, result: dict[str, Any], n: int = N_COMPARE) -> dict | None:
    if m.cop_x_m is None or m.points is None:
        return None
    w = phase.window
    cop = np.asarray(m.cop_x_m, dtype=float)[w] - ankle_origin(m, w)[0]
    cop_n = normalised(np.asarray(m.t_s)[w], cop, n)
    tma_n = normalised(result["trajectory"]["t"], result["trajectory"]["tma"], n)
    e = series_errors(tma_n, cop_n)
    return {"measured_cop_x_m": cop_n.tolist(), "predicted_tma_m": tma_n.tolist(),
            "rmse_m": e["rmse"], "correlation": e["correlation"], "max_abs_error_m": e["max_abs_error"]}


def compare_lift(result: dict[str, Any], m: MeasuredLift, phase: LiftPhase | None = None,
                 with_verdicts: bool = True, n: int = N_COMPARE) -> dict[str, Any]:
    """The comparison of a predicted result with a measured lift (dict, JSON-ready)."""
    m, phase = bounded_phase(m, phase or lift_phase(m))
    pq, pphi = predicted_angles(result, n)
    mq, mphi = measured_angles(m, phase, n)
    out: dict[str, Any] = {
        "n_samples": n,
        "lift_phase": {"t_start_s": phase.t_start_s, "t_end_s": phase.t_end_s, "duration_s": phase.duration_s,
                       "traced": phase.traced},
        "joint_angles": angle_table(pq, mq, JOINTS),
        "segment_angles": angle_table(pphi, mphi, SEGMENTS),
        "measured": {"joint_angles_deg": {k: v.tolist() for k, v in mq.items()},
                     "body_angle_deg": {k: v.tolist() for k, v in mphi.items()},
                     "points": measured_points(m, phase, n)},
        "cop_vs_tma": cop_vs_tma(m, phase, result, n),
    }
    if with_verdicts:
        mr = measured_result(m, result["task"], phase.window)
        out["measured_analysis"] = analyse(mr)
        tma_n = normalised(mr["trajectory"]["t"], mr["trajectory"]["tma"], n)
        if out["cop_vs_tma"] is not None:  # the measured motion's own TMA against its COP
            cop = np.asarray(out["cop_vs_tma"]["measured_cop_x_m"])
            out["cop_vs_tma"]["measured_tma_m"] = tma_n.tolist()
            out["cop_vs_tma"]["measured_tma_rmse_m"] = series_errors(tma_n, cop)["rmse"]
            model_cop = (out["measured_analysis"].get("balance") or {}).get("cop_x_m")
            if model_cop is not None:  # the analysis's dynamic COP (body and box) of the measured motion
                mc = normalised(mr["trajectory"]["t"], model_cop, n)
                e = series_errors(mc, cop)
                out["cop_vs_tma"].update(measured_model_cop_m=mc.tolist(), measured_model_cop_rmse_m=e["rmse"],
                                         measured_model_cop_correlation=e["correlation"])
    return out
