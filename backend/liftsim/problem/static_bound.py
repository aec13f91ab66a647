"""Bounds that say a task is impossible without the solver finding a motion (docs/workplace.md,
"Outcomes").

A lift ends with the box held still at the end target (and starts with it held still at the
start target): for a while the worker stands with the box in the hands at that point, at rest.
At rest the centre of pressure of body and box is the x of their joint centre of mass, and the
joint torques are the gravity torques (model/dynamics.py gravity_torques + grip_torques). So:

- balance: if no posture within the ranges of motion that puts the wrist on the target keeps
  that centre of mass BALANCE_MARGIN_M inside heel and toe, no motion of a task with
  `"balance": "feet"` can end (or start) there standing;
- strength: if every such posture needs more than the torque limit at some joint (today's
  posture-independent limits, seed eq. (13)), no motion can hold the box there.

Each is a small static optimisation over the five joint angles (Ipopt, from several starting
postures): the largest centre-of-pressure margin, and the smallest peak torque ratio, subject to
the wrist on the target. Both are relaxations of the task (no surfaces, no technique, no
dynamics), so a bound that fails here fails for the task. The spline's end has zero velocity but
not zero acceleration: an instant at the target with the body accelerating is not a hold, and
a worker who places a box holds it (docs/workplace.md says so where the bound is used).
"""

from __future__ import annotations

import itertools
from functools import lru_cache

import casadi as ca
import numpy as np

from liftsim.model import dynamics as dyn
from liftsim.model import kinematics as kin
from liftsim.model.body import N_BODY_PARAMS
from liftsim.settings import limit_blas_threads

limit_blas_threads()  # before the first nlpsol loads OpenBLAS (liftsim/settings.py)

BALANCE_MARGIN_M = 0.01  # the held problem's margin (problem/constraints.py BALANCE_MARGIN_M)
TOL = 1e-4  # a bound is claimed only when it fails by more than this (m of margin, or ratio)

_OPTS = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-9,
         "ipopt.max_iter": 300, "ipopt.linear_solver": "mumps"}


def _static_exprs():
    q = ca.SX.sym("q", 5)
    p = ca.SX.sym("p", N_BODY_PARAMS)
    m_box, grip, target = ca.SX.sym("m_box"), ca.SX.sym("grip", 2), ca.SX.sym("target", 2)
    zero = ca.SX.zeros(5)
    tau = dyn.inverse_dynamics(q, zero, zero, p, m_box) + dyn.grip_torques(q, zero, zero, p, m_box, grip)
    masses = [kin.seg_param(p, b, "mass") for b in kin.BODIES]
    m_body = sum(masses)
    w = kin.wrist(q, p)
    cop_x = (m_body * kin.whole_body_com(q, p)[0] + m_box * (w[0] + grip[0])) / (m_body + m_box)
    return q, p, m_box, grip, target, tau, cop_x, w - target


@lru_cache(maxsize=1)
def _solvers():
    """(balance solver, strength solver): built once per process."""
    q, p, m_box, grip, target, tau, cop_x, wres = _static_exprs()
    t = ca.SX.sym("t")
    feet = ca.SX.sym("feet", 2)  # heel_x, toe_x
    tau_lo, tau_hi = ca.SX.sym("tau_lo", 5), ca.SX.sym("tau_hi", 5)
    par = ca.vertcat(p, m_box, grip, target, feet, tau_lo, tau_hi)
    # balance: max t, cop − heel ≥ t, toe − cop ≥ t; optionally the torques within their limits
    bal = ca.nlpsol("static_balance", "ipopt", {
        "x": ca.vertcat(q, t), "p": par, "f": -t,
        "g": ca.vertcat(wres, cop_x - feet[0] - t, feet[1] - cop_x - t, tau - tau_lo, tau_hi - tau)}, _OPTS)
    # strength: min s, tau ≤ s·hi, tau ≥ s·lo (lo < 0 < hi)
    s = ca.SX.sym("s")
    stren = ca.nlpsol("static_strength", "ipopt", {
        "x": ca.vertcat(q, s), "p": par, "f": s,
        "g": ca.vertcat(wres, s * tau_hi - tau, tau - s * tau_lo)}, _OPTS)
    f_eval = ca.Function("static_eval", [q, par], [cop_x, tau, wres])
    return bal, stren, f_eval


def _seeds(lo: np.ndarray, hi: np.ndarray) -> list[np.ndarray]:
    """Starting postures: ankle, knee and hip each at a quarter and three quarters of its range,
    the arms at mid-range (8 of them)."""
    return [lo + np.array([a, k, h, 0.5, 0.5]) * (hi - lo)
            for a, k, h in itertools.product((0.25, 0.75), (0.25, 0.75), (0.25, 0.75))]


def static_bounds(rt, which: str) -> dict:
    """At the `which` ("start" | "end") target of a resolved task (problem/resolved.py):
    {max_cop_margin_m, balance_posture_deg, held_cop_margin_m (the torques within limits too;
    None when no posture found holds them), min_strength_ratio, strength_joint,
    strength_posture_deg}. The margin is the centre of pressure's distance inside the nearer of
    heel and toe (negative: outside)."""
    from liftsim.model.body import JOINTS

    task, body = rt.task, rt.body
    pt = getattr(task, which)
    lo, hi = rt.end_bounds(which)
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    par = np.r_[rt.p_body, task.box.mass, task.grip.x, task.grip.y, pt.x, pt.y, body.heel_x, body.toe_x,
                rt.torque_lo, rt.torque_hi]
    bal, stren, f_eval = _solvers()
    lbx, ubx = np.r_[lo, -np.inf], np.r_[hi, np.inf]
    inf_tau = np.full(10, np.inf)

    def balance_from(q0, held: bool):
        lbg = np.r_[0, 0, 0, 0, (np.zeros(10) if held else -inf_tau)]
        sol = bal(x0=np.r_[q0, 0.0], p=par, lbx=lbx, ubx=ubx, lbg=lbg, ubg=np.r_[0, 0, np.inf, np.inf, inf_tau])
        return np.asarray(sol["x"]).ravel() if bal.stats()["success"] else None

    best = {"free": None, "held": None, "strength": None}
    for q0 in _seeds(lo, hi):
        x = balance_from(q0, False)
        if x is not None and (best["free"] is None or x[5] > best["free"][5]):
            best["free"] = x
        sol = stren(x0=np.r_[q0, 2.0], p=par, lbx=np.r_[lo, 0.0], ubx=np.r_[hi, np.inf],
                    lbg=np.r_[0, 0, np.zeros(10)], ubg=np.r_[0, 0, np.full(10, np.inf)])
        if stren.stats()["success"]:
            x = np.asarray(sol["x"]).ravel()
            if best["strength"] is None or x[5] < best["strength"][5]:
                best["strength"] = x
    # both together: started from the most balanced and from the strongest posture found
    for start in (best["free"], best["strength"]):
        if start is not None:
            x = balance_from(start[:5], True)
            if x is not None and (best["held"] is None or x[5] > best["held"][5]):
                best["held"] = x
    out: dict = {"which": which, "max_cop_margin_m": None, "balance_posture_deg": None,
                 "held_cop_margin_m": None, "min_strength_ratio": None, "strength_joint": None,
                 "strength_posture_deg": None}
    if best["free"] is not None:
        out["max_cop_margin_m"] = float(best["free"][5])
        out["balance_posture_deg"] = dict(zip(JOINTS, np.degrees(best["free"][:5]).round(1).tolist()))
        cop = float(f_eval(best["free"][:5], par)[0])
        out["balance_cop_x_m"] = cop
    if best["held"] is not None:
        out["held_cop_margin_m"] = float(best["held"][5])
    if best["strength"] is not None:
        q = best["strength"][:5]
        tau = np.asarray(f_eval(q, par)[1]).ravel()
        ratio = np.where(tau >= 0, tau / rt.torque_hi, tau / rt.torque_lo)
        out["min_strength_ratio"] = float(best["strength"][5])
        out["strength_joint"] = JOINTS[int(np.argmax(ratio))]
        out["strength_posture_deg"] = dict(zip(JOINTS, np.degrees(q).round(1).tolist()))
    return out


def _feet_words(cop_x: float, heel_x: float, toe_x: float) -> str:
    if cop_x > toe_x:
        return f"{100 * (cop_x - toe_x):.1f} cm beyond the toe"
    if cop_x < heel_x:
        return f"{100 * (heel_x - cop_x):.1f} cm behind the heel"
    return f"{100 * min(cop_x - heel_x, toe_x - cop_x):.1f} cm inside the feet"


def impossible_reason(rt) -> tuple[str | None, dict]:
    """(reason in workplace words, or None when neither bound fails; the bounds at both ends)."""
    task, body = rt.task, rt.body
    bounds = {which: static_bounds(rt, which) for which in ("end", "start")}
    where = {"start": "at the pick-up (start)", "end": "at the put-down (end)"}
    for which, b in bounds.items():
        pt = getattr(task, which)
        at = (f"{where[which]}, hands {100 * pt.x:.0f} cm out and {100 * (pt.y + body.ankle_height):.0f} cm "
              f"above the floor")
        if b["min_strength_ratio"] is not None and b["min_strength_ratio"] > 1 + TOL:
            return (f"no posture can hold the {task.box.mass:g} kg box still {at}: every posture that puts the "
                    f"hands there needs at least {b['min_strength_ratio']:.2f}× the {b['strength_joint']} strength "
                    "(static torques against today's torque limits)"), bounds
        if task.balance != "feet":
            continue
        m = b["max_cop_margin_m"]
        if m is not None and m < BALANCE_MARGIN_M - TOL:
            words = _feet_words(b["balance_cop_x_m"], body.heel_x, body.toe_x)
            return (f"no posture holding the {task.box.mass:g} kg box still {at} keeps the centre of pressure "
                    f"on the feet ({100 * BALANCE_MARGIN_M:.0f} cm inside heel and toe): the best posture puts it "
                    f"{words}"), bounds
        held = b["held_cop_margin_m"]
        if m is not None and (held is None or held < BALANCE_MARGIN_M - TOL) and \
                b["min_strength_ratio"] is not None and b["min_strength_ratio"] <= 1 + TOL:
            # each alone is possible; together: the postures strong enough all leave the feet
            if held is not None:
                return (f"no posture holding the {task.box.mass:g} kg box still {at} is both within the "
                        f"torque limits and keeps the centre of pressure {100 * BALANCE_MARGIN_M:.0f} cm inside "
                        f"the feet: the best of those within the limits keeps it {100 * held:.2f} cm inside "
                        "heel and toe"), bounds
    return None, bounds
