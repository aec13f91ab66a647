"""Assemble the contract's Result dict from a solution vector (numpy; no CasADi symbols leave).

The dense trajectory is sampled from the solution's own continuous representation (the
transcription's `dense`: splines or the collocation polynomial), never interpolated from nodes.
Diagnostics (constraint violation, active limits) are recomputed here independently of the
solver's own constraint vector, with the exact (non-smoothed) collision test.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from liftsim.analysis.balance import cop_of
from liftsim.model import dynamics as dyn
from liftsim.model import kinematics as kin
from liftsim.model.blocks import model_block, series, trajectory_block
from liftsim.model.body import JOINTS, SEED_STATURE_M
from liftsim.model.strength import G, SOURCE as STRENGTH_SOURCE
from liftsim.problem import constraints as con
from liftsim.problem.capacity import STRENGTH_JOINTS, net_torque_bounds, strength_rows_batch
from liftsim.problem.task import normalise_task, subject_strength
from liftsim.transcription import native

N_SAMPLES = 121
ACTIVE_TOL_REL = 1e-3  # a limit is "active" within 0.1 % of its magnitude


_MAPPED: dict[int, object] = {}


@lru_cache
def _evaluator():
    """Everything `evaluate` returns at one sample, as one SX Function of (q, q̇, q̈, body, box
    mass, grip), compiled to C where a library of it is cached (transcription/native.py; compiled
    in the background the first time): the result and constraint generation evaluate it on a
    few hundred samples per solve."""
    q, qd, qdd = (ca.SX.sym(n, 5) for n in ("q", "qd", "qdd"))
    p, m_box, grip = ca.SX.sym("p", dyn.inverse_dynamics.numel_in(3)), ca.SX.sym("m_box"), ca.SX.sym("grip", 2)
    zero = ca.SX.zeros(5)
    outs = [dyn.inverse_dynamics(q, qd, qdd, p, m_box) + dyn.grip_torques(q, qd, qdd, p, m_box, grip),
            dyn.gravity_torques(q, p, m_box) + dyn.grip_torques(q, zero, zero, p, m_box, grip),
            kin.joint_positions(q, p), kin.segment_coms(q, p), kin.segment_angles(q), kin.whole_body_com(q, p),
            con.reaction_of(q, qd, qdd, p, m_box, grip)]
    f = ca.Function("result_evaluate", [q, qd, qdd, p, m_box, grip], outs)
    return native.compiled("result_evaluate", {"f": f}, background=True)["f"]


def _mapped(n):
    """The evaluator mapped over n samples, built once per n."""
    if n not in _MAPPED:
        _MAPPED[n] = _evaluator().map(n)
    return _MAPPED[n]


def evaluate(q, qd, qdd, p_body, m_box, grip=(0.0, 0.0)) -> dict:
    """Batch evaluation on (n, 5) arrays: torques, static torques, points, COMs, angles, the
    ground reaction on body and box (constraints.reaction_of). The torques hold the box at `grip`
    from the wrist (model/dynamics.py grip_torques)."""
    n = q.shape[0]
    tau, tau_s, pts, coms, phi, com, reaction = _mapped(n)(q.T, qd.T, qdd.T, p_body, m_box, ca.DM(grip))
    return {"tau": np.asarray(tau).T, "tau_static": np.asarray(tau_s).T,
            "points": np.asarray(pts).reshape(2, 6, n, order="F"),
            "coms": np.asarray(coms).reshape(2, 6, n, order="F"),
            "phi": np.asarray(phi).T, "com": np.asarray(com).T, "reaction": np.asarray(reaction).T}


def cop_x(ev: dict, ankle_height: float) -> np.ndarray:
    """Centre of pressure x (m, ankle frame) per sample of `evaluate`, analytic: the model's
    x_p R_y + h R_x = −τ_ankle (constraints.centre_of_pressure_rows)."""
    R = ev["reaction"]
    return cop_of(ev["tau"][:, 0], R[:, 0], R[:, 1], ankle_height)


def cop_excess_m(cop: np.ndarray, rt) -> np.ndarray:
    """How far each centre of pressure is outside what task `balance` holds (heel and toe, each
    constraints.BALANCE_MARGIN_M inside), m; 0 inside, and 0 throughout for balance "none"."""
    if rt.task.balance != "feet":
        return np.zeros_like(cop)
    lo, hi = rt.body.heel_x + con.BALANCE_MARGIN_M, rt.body.toe_x - con.BALANCE_MARGIN_M
    return np.maximum(np.maximum(lo - cop, cop - hi), 0.0)


def constraint_report(rt, q_nodes, tau_nodes, qd_nodes, qdd_nodes) -> dict:
    """Independent re-evaluation of every constraint at the nodes; returns max violations."""
    task = rt.task
    ev = evaluate_task(rt, q_nodes, qd_nodes, qdd_nodes)
    wr = ev["points"][:, 5, :]
    (lo_q, hi_q), (lo_t, hi_t) = (rt.rom_lo, rt.rom_hi), net_torque_bounds(rt)
    coll = con.collision_margins_exact_batch(ev["points"], ev["phi"], rt.P)
    v = {
        "inverse_dynamics_Nm": float(np.abs(tau_nodes - ev["tau"]).max()),
        "wrist_start_m": float(np.hypot(wr[0, 0] - task.start.x, wr[1, 0] - task.start.y)),
        "wrist_end_m": float(np.hypot(wr[0, -1] - task.end.x, wr[1, -1] - task.end.y)),
        # seed eq. (17) as the NLP holds it: relaxed above the destination (constraints.elevating)
        "elevating_m": float(max(0.0, (np.minimum(wr[1][:-1], task.end.y) - wr[1][1:]).max())),
        "rom_rad": float(max(0.0, (lo_q - q_nodes).max(), (q_nodes - hi_q).max())),
        "torque_Nm": float(max(0.0, (lo_t - tau_nodes).max(), (tau_nodes - hi_t).max())),
        "collision_m": float(max(0.0, -coll.min())),
        "floor_m": float(max(0.0, (-rt.body.ankle_height) - (wr[1] + task.grip.y - task.box.height / 2).min())),
        "centre_of_pressure_m": float(cop_excess_m(cop_x(ev, rt.body.ankle_height), rt).max()),
        "strength_Nm": strength_excess_Nm(rt, q_nodes, qd_nodes, tau_nodes),
    }
    return v


def strength_excess_Nm(rt, q, qd, tau) -> float:
    """How far the active torque exceeds k times the subject's strength (problem/capacity.py), N·m;
    0 where the task does not hold strength."""
    if not rt.strength_held:
        return 0.0
    rows = strength_rows_batch(q, qd, tau, rt.P) * np.repeat(rt.torque_scale[list(STRENGTH_JOINTS)], 2)
    return float(max(0.0, -rows.min()))


def limit_check_report(rt, states) -> dict:
    """Torque-limit, ROM, collision and centre-of-pressure violations at the extra check times
    (recomputed with numpy, the collision with the exact test)."""
    q, qd, qdd = states
    ev = evaluate_task(rt, q, qd, qdd)
    tau = ev["tau"]
    (lo_q, hi_q), (lo_t, hi_t) = (rt.rom_lo, rt.rom_hi), net_torque_bounds(rt)
    coll = con.collision_margins_exact_batch(ev["points"], ev["phi"], rt.P)
    return {"torque_checks_Nm": float(max(0.0, (lo_t - tau).max(), (tau - hi_t).max())),
            "strength_checks_Nm": strength_excess_Nm(rt, q, qd, tau),
            "rom_checks_rad": float(max(0.0, (lo_q - q).max(), (q - hi_q).max())),
            "collision_checks_m": float(max(0.0, -coll.min())),
            "centre_of_pressure_checks_m": float(cop_excess_m(cop_x(ev, rt.body.ankle_height), rt).max())}


def dense_clearance(ev: dict, t, P) -> dict:
    """Smallest exact clearance over the dense samples, its time and what it is between: the
    body–box margin (separating-axis margin of seed eqs. (20)–(22), not smoothed) and the
    surfaces' (problem/surfaces.py); negative = penetration. `min_dense_clearance_segment` names
    the body segment nearest the box, as before; the surface clearance is reported beside it."""
    m = con.collision_margins_exact_batch(ev["points"], ev["phi"], P)
    nb = len(con.COLLISION_SEGMENTS)
    k, i = np.unravel_index(int(np.argmin(m[:, :nb])), m[:, :nb].shape)
    ks, js = np.unravel_index(int(np.argmin(m[:, nb:])), m[:, nb:].shape)
    return {"min_dense_clearance_m": float(m[k, i]), "min_dense_clearance_t_s": float(np.asarray(t)[k]),
            "min_dense_clearance_segment": con.COLLISION_SEGMENTS[i],
            "min_surface_clearance_m": float(m[ks, nb + js]), "min_surface_clearance_t_s": float(np.asarray(t)[ks]),
            "min_surface_clearance_of": con.CLEARANCES[nb + js]}


def evaluate_task(rt, q, qd, qdd) -> dict:
    """`evaluate` with the resolved task's body, box mass and grip."""
    return evaluate(q, qd, qdd, rt.p_body, rt.task.box.mass, (rt.task.grip.x, rt.task.grip.y))


def active_limits(t_nodes, q_nodes, tau_nodes, rt) -> list[dict]:
    out = []
    lo_q, hi_q, lo_t, hi_t = rt.rom_lo, rt.rom_hi, rt.torque_lo, rt.torque_hi
    for kind, vals, lo, hi, unit in (("torque", tau_nodes, lo_t, hi_t, "N·m"),
                                     ("range_of_motion", np.degrees(q_nodes), np.degrees(lo_q),
                                      np.degrees(hi_q), "deg")):
        for i, j in enumerate(JOINTS):
            for side, lim in (("lower", lo[i]), ("upper", hi[i])):
                tol = ACTIVE_TOL_REL * max(1.0, abs(lim))
                hit = np.abs(vals[:, i] - lim) <= tol
                if hit.any():
                    out.append({"kind": kind, "joint": j, "bound": side, "limit": float(lim),
                                "unit": unit, "t": [float(t) for t in np.asarray(t_nodes)[hit]]})
    return out


def build_result(rt, built, x, solver_info: dict) -> dict:
    """The contract's Result for design vector `x` of transcription `built`, for the resolved
    task `rt` (problem.resolved.ResolvedTask)."""
    task, body, P, p_body = rt.task, rt.body, rt.P, rt.p_body
    T = task.duration
    t = np.linspace(0.0, T, N_SAMPLES)
    q, qd, qdd = built.dense(x, P, t)
    ev = evaluate_task(rt, q, qd, qdd)
    t_nodes = built.node_times(x, P)
    q_nodes, tau_nodes = built.node_states(x, P)
    qn, qdn, qddn = built.dense(x, P, t_nodes)
    viol = constraint_report(rt, q_nodes, tau_nodes, qdn, qddn)
    n_checks = 0
    t_chk = built.check_times(x, P)
    if t_chk is not None:  # paper limit_checks "dense": limits between the sequences
        n_checks = len(t_chk)
        viol.update(limit_check_report(rt, built.dense(x, P, t_chk)))
    tau_a = ev["tau"][:, 0]
    solver_info = dict(solver_info)
    solver_info.update({
        "constraint_violation": max(viol["inverse_dynamics_Nm"] / 100.0, *[v for k, v in viol.items()
                                                                           if k != "inverse_dynamics_Nm"]),
        "constraint_violations": viol,
        "active_limits": active_limits(t_nodes, q_nodes, tau_nodes, rt),
        "objective_terms": {
            "ankle_torque_sum_sq_nodes_Nm2": float(np.sum(tau_nodes[:, 0] ** 2)),  # seed eq. (14-B)
            "ankle_torque_integral_Nm2s": float(np.trapezoid(tau_a**2, t)),  # seed eq. (14-A)
            "dynamic_effort_integral_s": float(np.trapezoid(
                np.sum((ev["tau"] / rt.torque_scale) ** 2, axis=1), t)),
        },
        "peak_dense_torque_over_limit": _peak_over_limit(ev["tau"], rt),
        "n_limit_check_times": n_checks,  # extra torque/ROM/collision check times between the nodes
        **dense_clearance(ev, t, P),
    })
    return {
        "task": normalise_task(task),
        "model": {**model_block(body, task.box.mass, (task.grip.x, task.grip.y)), "strength": strength_block(task, body)},
        "solver": solver_info,
        "trajectory": trajectory_block(t, q, qd, qdd, ev, task.box.depth, task.box.height,
                                       (task.grip.x, task.grip.y)),
        "nodes": {
            "t": [float(v) for v in t_nodes],
            "joint_angles_deg": series(np.degrees(q_nodes)),
            "joint_torques_Nm": series(tau_nodes),
            "joint_velocities_deg_s": series(np.degrees(qdn)),
            "joint_accelerations_deg_s2": series(np.degrees(qddn)),
        },
        "analysis": {},
    }


def strength_block(task, body) -> dict:
    """Whose strength the analysis holds (analysis/capable.py): the subject's sex and strength
    percentile and body weight × height, N·m, the normalisation of model/strength.py. A subject
    without a stature (the seed's Table 3, an explicit table) takes the seed's 1.70 m, as the
    torque limits do (model/body.py strength_scaled_limits)."""
    sex, pct = subject_strength(task.subject)
    stature = float(getattr(task.subject, "stature_m", SEED_STATURE_M))
    mass = float(getattr(task.subject, "mass_kg", body.total_mass))
    return {"sex": sex, "strength_percentile": pct, "stature_m": stature, "mass_kg": mass,
            "weight_height_Nm": mass * G * stature, "source": STRENGTH_SOURCE}


def _peak_over_limit(tau, rt) -> dict:
    """Largest |τ| / limit on the dense samples per joint."""
    r = np.where(tau >= 0, tau / rt.torque_hi, tau / rt.torque_lo)
    return {j: float(r[:, i].max()) for i, j in enumerate(JOINTS)}
