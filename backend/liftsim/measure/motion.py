"""From a measured lift to LiftSim's coordinates, and a result-shaped dict of it.

Joint angles from joint centres invert `model/kinematics.py` (seed §2.1, absolute angles):
    φ_seg = atan2(Δy, Δx) of each segment's proximal→distal joint centres;
    q_ankle = 90° − φ_shank, q_knee = φ_thigh − φ_shank, q_hip = φ_thigh − φ_trunk,
    q_shoulder = φ_ua − φ_trunk + 180°, q_elbow = φ_fa − φ_ua.
The trunk is the hip→shoulder line (the 5-DOF body has one rigid trunk). Angles are unwrapped
in time. The ankle frame's origin is the ankle centre averaged over the samples used (LiftSim's
ankle is fixed; the measured one moves a few millimetres).

Derivatives for inverse dynamics: q is resampled on a uniform grid, low-passed by a zero-lag
(forward-backward) 2nd-order Butterworth filter at `cutoff_Hz` (6 Hz by default, the order of
the cut-offs Winter 2009, *Biomechanics and Motor Control of Human Movement*, ch. 2, uses for
whole-body motion) and differentiated by a cubic spline.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import butter, filtfilt

from liftsim.measure.format import JOINTS, SEGMENTS, MeasuredLift
from liftsim.model.blocks import model_block, trajectory_block
from liftsim.model.newton_euler import evaluate_ne
from liftsim.problem.task import parse_task, task_body

_PROXIMAL_DISTAL = {"shank": ("ankle", "knee"), "thigh": ("knee", "hip"), "trunk": ("hip", "shoulder"),
                    "upper_arm": ("shoulder", "elbow"), "forearm": ("elbow", "wrist")}


def segment_angles_rad(points: dict[str, np.ndarray]) -> np.ndarray:
    """(n, 5) absolute angles of shank, thigh, trunk, upper_arm, forearm, CCW from +x, unwrapped."""
    cols = []
    for s in SEGMENTS:
        a, b = (np.asarray(points[k], dtype=float) for k in _PROXIMAL_DISTAL[s])
        d = b - a
        cols.append(np.unwrap(np.arctan2(d[:, 1], d[:, 0])))
    return np.stack(cols, axis=1)


def q_from_segment_angles(phi: np.ndarray) -> np.ndarray:
    """Inverse of kinematics._angles_expr: (n, 5) segment angles -> (n, 5) q, radians."""
    sh, th, tr, ua, fa = phi.T
    q = np.stack([np.pi / 2 - sh, th - sh, th - tr, ua - tr + np.pi, fa - ua], axis=1)
    # the same posture, 2π apart, is the same q: bring the start into (−π, π]
    return q - 2 * np.pi * np.round(q[:1] / (2 * np.pi))


def segment_angles_from_q(q: np.ndarray) -> np.ndarray:
    """kinematics._angles_expr in numpy (shank, thigh, trunk, upper_arm, forearm)."""
    sh = np.pi / 2 - q[:, 0]
    th = sh + q[:, 1]
    tr = th - q[:, 2]
    ua = tr - np.pi + q[:, 3]
    return np.stack([sh, th, tr, ua, ua + q[:, 4]], axis=1)


def joint_angles_rad(m: MeasuredLift) -> np.ndarray:
    """(n, 5) q of every sample, radians."""
    if m.joint_angles_deg is not None:
        return np.radians(np.stack([m.joint_angles_deg[j] for j in JOINTS], axis=1))
    if m.body_angle_deg is not None:
        phi = np.radians(np.stack([m.body_angle_deg[s] for s in SEGMENTS], axis=1))
        return q_from_segment_angles(np.unwrap(phi, axis=0))
    return q_from_segment_angles(segment_angles_rad({k: np.asarray(v) for k, v in m.points.items()}))


def ankle_origin(m: MeasuredLift, window: slice = slice(None)) -> np.ndarray | None:
    """Mean ankle centre over `window` in the measurement's frame (None without points)."""
    if m.points is None:
        return None
    return np.asarray(m.points["ankle"], dtype=float)[window].mean(axis=0)


def smooth_states(t: np.ndarray, q: np.ndarray, cutoff_Hz: float | None = 6.0, n_out: int | None = None):
    """(t_uniform, q, qd, qdd) on a uniform grid of n_out samples over [t0, t1]."""
    t = np.asarray(t, dtype=float)
    n_out = n_out or len(t)
    tu = np.linspace(t[0], t[-1], n_out)
    qu = CubicSpline(t, q, axis=0)(tu)
    fs = (n_out - 1) / (t[-1] - t[0])
    if cutoff_Hz is not None and cutoff_Hz < fs / 2 and n_out > 9:
        b, a = butter(2, cutoff_Hz / (fs / 2))
        qu = filtfilt(b, a, qu, axis=0, padtype="odd", padlen=min(3 * max(len(a), len(b)), n_out - 1))
    sp = CubicSpline(tu, qu, axis=0)
    return tu, qu, sp(tu, 1), sp(tu, 2)


def measured_result(m: MeasuredLift, task: dict[str, Any], window: slice = slice(None),
                    cutoff_Hz: float | None = 6.0) -> dict[str, Any]:
    """A dict shaped like an engine result (contract "Result": task, model, trajectory) for
    the measured motion over `window`, so `liftsim.analysis.analyse` reads it as it reads a
    prediction. The body is the task's subject; torques are inverse dynamics of the measured q
    with the box held at the task's grip, as in the prediction, by the Newton–Euler recursion of
    `model/newton_euler.py` (equal to the engine's Lagrangian form, tests/model/test_evaluate_ne.py)."""
    tk = parse_task(task)
    body = task_body(tk)
    t_all = np.asarray(m.t_s, dtype=float)[window]
    tu, q, qd, qdd = smooth_states(t_all - t_all[0], joint_angles_rad(m)[window], cutoff_Hz)
    grip = (tk.grip.x, tk.grip.y)
    ev = evaluate_ne(q, qd, qdd, body, tk.box.mass, grip)
    traj = trajectory_block(tu, q, qd, qdd, ev, tk.box.depth, tk.box.height, grip)
    model = model_block(body, tk.box.mass, grip)
    return {"task": tk.model_dump(mode="json"), "model": model, "trajectory": traj,
            "solver": {"status": "measured", "note": "inverse dynamics of a measured motion; no solve"},
            "measured": {"name": m.name, "cutoff_Hz": cutoff_Hz, "t0_s": float(t_all[0])}}
