"""Why a solve failed, in words, from its result: the strength a motion needs beyond the body's
limits, and the constraint groups still violated (the reasons of solve.SolveFailed)."""

from __future__ import annotations

import numpy as np


def strength_shortfall(result: dict) -> str:
    """Where the failed motion needs more strength than the body has: the joint, the torque it
    needs against its limit, and when (inverse dynamics on the dense trajectory)."""
    lim = result["model"]["joint_torque_limits_Nm"]
    traj = result["trajectory"]
    worst = None
    for j, (lo, hi) in lim.items():
        tau = np.asarray(traj["joint_torques_Nm"][j])
        ratio = np.where(tau >= 0, tau / hi, tau / lo)
        k = int(np.argmax(ratio))
        if ratio[k] > 1.0 + 1e-6 and (worst is None or ratio[k] > worst[0]):
            worst = (float(ratio[k]), j, float(tau[k]), lo if tau[k] < 0 else hi, traj["t"][k])
    if worst is None:
        return ""
    r, j, tau, limit, t = worst
    return (f"; the motion needs {r:.2f}× the {j} strength ({tau:.0f} N·m against a limit of {limit:.0f} N·m) "
            f"at t = {t:.2f} s")


# what ranks as one unit of violation, by the group's unit (its name's suffix): a centimetre, a
# degree and a couple of newton-metres (liftsim.refine ranks 1 cm of penetration with 1 % of a
# joint's torque scale, a few N·m), so that metres and newton-metres are not compared as numbers
RANK_UNITS = (("_Nm", 2.0), ("_m", 0.01), ("_rad", float(np.radians(1.0))))


def _rank(group: str, value: float) -> float:
    return value / next((u for suffix, u in RANK_UNITS if group.endswith(suffix)), 1.0)


def worst_violations(result: dict, tol: float = 1e-6) -> str:
    """The constraint groups the failed solution still violates, worst first (the 'why'), each
    group's violation counted in RANK_UNITS."""
    viol = result.get("solver", {}).get("constraint_violations") or {}
    bad = sorted(((v, k) for k, v in viol.items() if v > tol), key=lambda vk: _rank(vk[1], vk[0]), reverse=True)
    if not bad:
        return ""
    return "; still violated: " + ", ".join(f"{k} by {v:.3g}" for v, k in bad[:3])

