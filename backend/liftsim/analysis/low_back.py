"""Low-back load at L5/S1: net moment and disc compression by the single-equivalent-muscle model.

Chaffin DB, Andersson GBJ, Martin BJ, Occupational Biomechanics (4th ed., 2006), ch. 6: the
erector spinae act as one equivalent muscle with a moment arm of 5 cm about L5/S1, so

    F_c = |M_L5/S1| / 0.05 m + F_axial

with F_axial the force the body above L5/S1 presses on it along the trunk axis. We keep
Chaffin's 5 cm, the figure 3DSSPP-style analyses and their limits are read with; a CT
measurement of the erector spinae arm at the lumbosacral joint (Németh & Ohlsén 1986, Spine
11:158) is about 7 cm, which would lower the muscle term by some 30 % (docs/ergonomics.md).
Limits: NIOSH back compression design (action) limit 3400 N and upper limit 6400 N, as
reported by 3DSSPP (Waters et al. 1993, section on biomechanical criterion).

Site: L5/S1, placed on the trunk segment and loaded top-down by Newton–Euler over everything
above it (`liftsim.analysis.lumbar`, sources there). Dynamic: from the motion's accelerations
(inertia included); F_axial is the axial component of the net force. Static: the same postures
with no velocity or acceleration, so M is the moment of the weights and F_axial = (weight above
L5/S1 + load)·cos(trunk angle from vertical), Chaffin's static form; what a 3DSSPP-style static
analysis gives. The verdict reads the dynamic L5/S1 peak.

The hip-based figure (the hip's net moment through the same model, as earlier versions
reported) is kept as `hip_based` for comparing with those results; it overstates the moment
by the lever from the hip up to L5/S1.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from liftsim.analysis import lumbar

MOMENT_ARM_M = 0.05
ACTION_LIMIT_N = 3400.0
MAX_LIMIT_N = 6400.0
UPPER_BODY = ("trunk", "head", "upper_arm", "forearm")
SITE = "L5/S1"


def compression_N(moment_Nm: np.ndarray, trunk_from_vertical_deg: np.ndarray,
                  upper_body_weight_N: float, load_weight_N: float) -> np.ndarray:
    """Chaffin's static single-equivalent-muscle compression: muscle force plus the axial weight."""
    axial = (upper_body_weight_N + load_weight_N) * np.cos(np.radians(trunk_from_vertical_deg))
    return compression_from_axial_N(moment_Nm, axial)


def compression_from_axial_N(moment_Nm: np.ndarray, axial_N: np.ndarray) -> np.ndarray:
    """Single-equivalent-muscle compression: |M| / moment arm plus the axial force."""
    return np.abs(np.asarray(moment_Nm, dtype=float)) / MOMENT_ARM_M + np.asarray(axial_N, dtype=float)


def verdict(peak_N: float) -> str:
    if peak_N <= ACTION_LIMIT_N:
        return f"peak compression {peak_N:.0f} N is within the 3400 N action limit"
    if peak_N <= MAX_LIMIT_N:
        return f"peak compression {peak_N:.0f} N exceeds the 3400 N action limit (below the 6400 N upper limit)"
    return f"peak compression {peak_N:.0f} N exceeds the 6400 N upper limit"


def compression_note(lb: dict[str, Any]) -> str:
    """Why the dynamic and the static compression of one lift differ, with the numbers at the
    sample where they differ most: the dynamic figure adds the inertia of everything above L5/S1
    (trunk, head, arms, box) to its weight, so it is higher while those parts speed up upwards and
    lower while they slow down (the end of a lift); the static one is the weight at the same posture."""
    dyn = np.asarray(lb.get("compression_N") or [], dtype=float)
    sta = np.asarray(lb.get("static_compression_N") or [], dtype=float)
    peak_d, peak_s = lb["peak_compression_N"], lb.get("peak_static_compression_N")
    head = f"Dynamic compression peaks at {peak_d:.0f} N, the static estimate at the same postures at {peak_s:.0f} N"
    if dyn.size == 0 or dyn.size != sta.size:
        return head + ": the dynamic figure adds the inertia of trunk, arms and box to their weight."
    k = int(np.argmax(np.abs(dyn - sta)))
    when = "slow down" if dyn[k] < sta[k] else "speed up"
    t_k = (lb.get("t_s") or [None] * dyn.size)[k]
    at = f" at t = {t_k:.2f} s" if t_k is not None else ""
    return (f"{head}. They differ most{at} ({dyn[k]:.0f} against {sta[k]:.0f} N): the dynamic figure adds the "
            f"inertia of trunk, arms and box to their weight, and there they {when}, "
            f"{'unloading' if dyn[k] < sta[k] else 'loading'} the back; the static estimate is the weight alone.")


def _hip_based(traj: dict[str, Any], t: np.ndarray, trunk_from_vertical: np.ndarray,
               upper_weight_N: float, load_weight_N: float) -> dict[str, Any]:
    moment = np.asarray(traj["joint_torques_Nm"]["hip"], dtype=float)
    comp = compression_N(moment, trunk_from_vertical, upper_weight_N, load_weight_N)
    i = int(np.argmax(comp))
    return {"site": "hip (the trunk's base)", "moment_Nm": moment.tolist(), "compression_N": comp.tolist(),
            "peak_compression_N": float(comp[i]), "peak_time_s": float(t[i]),
            "note": "the hip's net moment through the same model: earlier versions' figure, not the verdict"}


def low_back(result: dict[str, Any], split: lumbar.TrunkSplit | None = None) -> dict[str, Any]:
    traj, model = result["trajectory"], result["model"]
    split = split or lumbar.published_split()
    g = float(model.get("gravity", 9.81))
    t = np.asarray(traj["t"], dtype=float)
    masses = {b["name"]: float(b["mass"]) for b in model["bodies"]}
    box_mass = float(model.get("box_mass", result.get("task", {}).get("box", {}).get("mass", 0.0)))
    # body_angle_deg is CCW from +x; upright trunk is 90 deg; forward lean is positive here
    trunk_from_vertical = 90.0 - np.asarray(traj["body_angle_deg"]["trunk"], dtype=float)

    q, qd, qdd, acc_source = lumbar.joint_states(traj)
    dyn = lumbar.l5s1_load(q, qd, qdd, model, box_mass, split)
    zero = np.zeros_like(q)
    sta = lumbar.l5s1_load(q, zero, zero, model, box_mass, split)
    cut = dyn["cut"]
    above_kg = cut["upper_mass_kg"] + sum(masses.get(n, 0.0) for n in UPPER_BODY[1:])
    moment, comp = dyn["moment_Nm"], compression_from_axial_N(dyn["moment_Nm"], dyn["axial_N"])
    s_moment, s_comp = sta["moment_Nm"], compression_from_axial_N(sta["moment_Nm"], sta["axial_N"])
    i, j = int(np.argmax(comp)), int(np.argmax(s_comp))
    out = {
        "site": SITE,
        "site_source": lumbar.SOURCE,
        "method": ("single equivalent muscle (Chaffin et al. 2006): F_c = |M|/0.05 m + axial force; M and the "
                   "axial force at L5/S1 by Newton-Euler over the body above it (upper trunk, head, arms, box)"),
        "acceleration_source": acc_source,
        "moment_arm_m": MOMENT_ARM_M,
        "l5s1_from_hip_m": cut["l5s1_from_hip_m"],
        "trunk_below_l5s1_kg": cut["lower_mass_kg"],
        "mass_above_l5s1_kg": above_kg,
        "upper_body_mass_kg": above_kg,
        "l5s1_point": dyn["point"].tolist(),
        "trunk_from_vertical_deg": trunk_from_vertical.tolist(),
        "moment_Nm": moment.tolist(),
        "axial_force_N": dyn["axial_N"].tolist(),
        "shear_force_N": dyn["shear_N"].tolist(),
        "compression_N": comp.tolist(),
        "t_s": t.tolist(),
        "peak_compression_N": float(comp[i]),
        "peak_time_s": float(t[i]),
        "peak_moment_Nm": float(moment[np.argmax(np.abs(moment))]),
        "action_limit_N": ACTION_LIMIT_N,
        "max_limit_N": MAX_LIMIT_N,
        "exceeds_action_limit": bool(comp[i] > ACTION_LIMIT_N),
        "exceeds_max_limit": bool(comp[i] > MAX_LIMIT_N),
        "verdict": verdict(float(comp[i])),
        "static_moment_Nm": s_moment.tolist(),
        "static_compression_N": s_comp.tolist(),
        "peak_static_compression_N": float(s_comp[j]),
        "peak_static_time_s": float(t[j]),
        "dynamic_over_static": float(comp[i] / s_comp[j]) if s_comp[j] > 0 else None,
        "dynamic_vs_static_note": "",
        "hip_based": _hip_based(traj, t, trunk_from_vertical, sum(masses.get(n, 0.0) for n in UPPER_BODY) * g,
                                box_mass * g),
    }
    out["dynamic_vs_static_note"] = compression_note(out)
    return out
