"""Recursive Newton–Euler inverse dynamics in plain numpy: the independent check of the
Lagrangian `liftsim.model.dynamics.inverse_dynamics` (seed eqs. (3)–(12)).

Nothing here is shared with the Lagrangian code: no Jacobians, no energy, no CasADi. It uses
only the shared geometry of docs/contract.md, Conventions (ankle at the origin, x forward, y up, gravity −y):

    φ_shank = 90° − q_ankle,  φ_thigh = φ_shank + q_knee,  φ_trunk = φ_thigh − q_hip,
    φ_ua = φ_trunk − 180° + q_shoulder,  φ_fa = φ_ua + q_elbow;  the head rides on the trunk
    (base at the shoulder point, axis continuing the trunk axis, angle φ_trunk).

Outward recursion (planar rigid links, u = (cos φ, sin φ), n = (−sin φ, cos φ)):
    ω_i = dφ_i/dt,  α_i = d²φ_i/dt²
    a(point at s along link i) = a(proximal joint) + s (α_i n_i − ω_i² u_i)
Inward recursion, from the box to the ankle. The box is a point mass at r = grip from the wrist
with a constant orientation (no angular momentum), so the hands push on it with
    F_box = m_box (a_wrist − g_vec) = m_box (g ŷ + a_wrist)          (seed eq. (12) + inertia)
and hold its moment about the wrist, M_box = r × F_box (zero for the seed's box at the wrist).
and for each rigid group G_i carried by joint i (link i plus the head, for the trunk):
    F_i = Σ_{b∈G_i} m_b (a_b − g_vec) + F_{i+1}
    M_i = Σ_{b∈G_i} [I_b α_b + (r_b − r_i) × m_b (a_b − g_vec)] + M_{i+1} + (r_{i+1} − r_i) × F_{i+1}
where M_i is the moment (about +z) the proximal side applies to link i at joint i. The
generalised torques follow from virtual work, Σ M_i δ(φ_i − φ_{i−1}) (φ_0 = 0, the ground):
    φ_shank − 0 = 90° − q_ankle ⇒ τ_ankle = −M_ankle;   φ_thigh − φ_shank = q_knee ⇒ τ_knee = M_knee
    φ_trunk − φ_thigh = −q_hip ⇒ τ_hip = −M_hip;  φ_ua − φ_trunk = q_sh − 180° ⇒ τ_sh = M_sh
    φ_fa − φ_ua = q_elbow ⇒ τ_elbow = M_elbow
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from liftsim.model.body import BODIES, N_BODY_PARAMS, PARAMS_PER_SEGMENT, BodyModel

# chain order of the moving links (the head is not a link: it rides on the trunk)
LINKS: tuple[str, ...] = ("shank", "thigh", "trunk", "upper_arm", "forearm")
# dφ_link/dq: the angle offsets are constant, so the same matrix maps q̇→ω and q̈→α
_PHI_OF_Q = np.array(
    [
        [-1, 0, 0, 0, 0],  # shank
        [-1, 1, 0, 0, 0],  # thigh
        [-1, 1, -1, 0, 0],  # trunk (and head)
        [-1, 1, -1, 1, 0],  # upper arm
        [-1, 1, -1, 1, 1],  # forearm
    ],
    dtype=float,
)
_PHI_OFFSET = np.array([np.pi / 2, np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2])
# generalised torque = sign · (moment about +z on the distal link), from the virtual work above
_TAU_SIGN = np.array([-1.0, 1.0, -1.0, 1.0, 1.0])


@dataclass(frozen=True)
class _Seg:
    length: float
    mass: float
    com: float
    inertia: float


def _segments(body: BodyModel | np.ndarray) -> tuple[dict[str, _Seg], float]:
    """Segment table and gravity from a BodyModel or a `body_param_vector` array."""
    if isinstance(body, BodyModel):
        segs = {s.name: _Seg(s.length, s.mass, s.com, s.inertia) for s in body.segments}
        return segs, float(body.gravity)
    p = np.asarray(body, dtype=float).ravel()
    if p.size != N_BODY_PARAMS:
        raise ValueError(f"body parameter vector must have {N_BODY_PARAMS} entries, got {p.size}")
    k = PARAMS_PER_SEGMENT
    segs = {b: _Seg(*p[k * i: k * i + 4]) for i, b in enumerate(BODIES)}
    return segs, float(p[-1])


def _cross(r: np.ndarray, f: np.ndarray) -> float:
    return float(r[0] * f[1] - r[1] * f[0])


def link_kinematics(q, qd, qdd, body: BodyModel | np.ndarray) -> dict:
    """Outward recursion: joint and COM positions, velocities, accelerations, ω and α.

    Returns dict with `phi`, `omega`, `alpha` (5 links), `joint_pos/vel/acc` (6 points:
    ankle..wrist, shape (6, 2)) and `body_pos/vel/acc` {body: (2,)} for all six bodies.
    Given (n, 5) arrays it works on all n samples at once: every output gains a leading axis n.
    """
    segs, _ = _segments(body)
    q, qd, qdd = (np.asarray(v, dtype=float) for v in (q, qd, qdd))
    single = q.ndim == 1
    q, qd, qdd = (np.atleast_2d(v) for v in (q, qd, qdd))
    n = q.shape[0]
    phi = q @ _PHI_OF_Q.T + _PHI_OFFSET
    om = qd @ _PHI_OF_Q.T
    al = qdd @ _PHI_OF_Q.T
    jp = np.zeros((n, 6, 2))
    jv = np.zeros((n, 6, 2))
    ja = np.zeros((n, 6, 2))
    bp, bv, ba = {}, {}, {}

    def along(i, s):
        c, sn = np.cos(phi[:, i]), np.sin(phi[:, i])
        u = np.stack([c, sn], axis=-1)
        nrm = np.stack([-sn, c], axis=-1)
        w, a = om[:, i, None], al[:, i, None]
        return s * u, s * w * nrm, s * (a * nrm - w ** 2 * u)

    for i, name in enumerate(LINKS):
        dp, dv, da = along(i, segs[name].com)
        bp[name], bv[name], ba[name] = jp[:, i] + dp, jv[:, i] + dv, ja[:, i] + da
        dp, dv, da = along(i, segs[name].length)
        jp[:, i + 1], jv[:, i + 1], ja[:, i + 1] = jp[:, i] + dp, jv[:, i] + dv, ja[:, i] + da
        if name == "trunk":  # head: base at the shoulder point (joint 3), trunk axis
            dp, dv, da = along(i, segs["head"].com)
            bp["head"], bv["head"], ba["head"] = jp[:, 3] + dp, jv[:, 3] + dv, ja[:, 3] + da
    out = dict(phi=phi, omega=om, alpha=al, joint_pos=jp, joint_vel=jv, joint_acc=ja,
               body_pos=bp, body_vel=bv, body_acc=ba)
    if single:
        out = {k: ({b: x[0] for b, x in v.items()} if isinstance(v, dict) else v[0]) for k, v in out.items()}
    return out


def inverse_dynamics_ne(q, qd, qdd, body: BodyModel | np.ndarray, m_box: float, grip=(0.0, 0.0)) -> np.ndarray:
    """Generalised joint torques τ (5, N·m, flexion-positive) by recursive Newton–Euler, the box's
    centre at `grip` (m, x forward, y up) from the wrist."""
    segs, g = _segments(body)
    kin = link_kinematics(q, qd, qdd, body)
    jp, ja, bp, ba, al = kin["joint_pos"], kin["joint_acc"], kin["body_pos"], kin["body_acc"], kin["alpha"]
    g_vec = np.array([0.0, -g])
    # force the forearm applies to the box at the wrist, and the moment that keeps the box's
    # orientation constant (zero about the box's own centre, so r × F about the wrist)
    F_next = float(m_box) * (ja[5] - g_vec)
    M_next = _cross(np.asarray(grip, dtype=float), F_next)
    moments = np.zeros(5)
    for i in reversed(range(5)):
        group = ("trunk", "head") if LINKS[i] == "trunk" else (LINKS[i],)
        F = F_next.copy()
        M = M_next + _cross(jp[i + 1] - jp[i], F_next)
        for b in group:
            f_b = segs[b].mass * (ba[b] - g_vec)  # m (a − g): what the link must be pushed with
            F += f_b
            M += segs[b].inertia * al[i] + _cross(bp[b] - jp[i], f_b)
        moments[i] = M
        F_next, M_next = F, M
    return _TAU_SIGN * moments


def ankle_moment_z(tau_ankle):
    """Moment about +z that the foot applies to the shank at the ankle: −τ_ankle (φ_shank = 90° − q_ankle)."""
    return -np.asarray(tau_ankle, dtype=float)


def mechanical_energy(q, qd, body: BodyModel | np.ndarray, m_box: float) -> tuple[float, float]:
    """(kinetic, potential) energy in J from the link velocities above, box included as a point
    mass at the wrist; potential zero at y = 0 (the ankle)."""
    segs, g = _segments(body)
    kin = link_kinematics(q, qd, np.zeros(5), body)
    om = dict(zip(LINKS, kin["omega"]))
    om["head"] = om["trunk"]
    K = sum(0.5 * segs[b].mass * kin["body_vel"][b] @ kin["body_vel"][b] + 0.5 * segs[b].inertia * om[b] ** 2
            for b in BODIES)
    V = sum(segs[b].mass * g * kin["body_pos"][b][1] for b in BODIES)
    vw = kin["joint_vel"][5]
    K += 0.5 * m_box * vw @ vw
    V += m_box * g * kin["joint_pos"][5][1]
    return float(K), float(V)


def evaluate_ne(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, body: BodyModel | np.ndarray, m_box: float,
                grip=(0.0, 0.0)) -> dict:
    """Numpy batch evaluation on (n, 5) arrays with the same keys and shapes as
    `liftsim.result.evaluate` (tau, tau_static, points (2, 6, n), coms (2, 6, n), phi (n, 6) in
    BODIES order, com (n, 2), reaction (n, 2): the ground reaction on body and box, Σ m a + M g ŷ),
    computed by this module's Newton–Euler recursion: no CasADi, so processes that read measured
    motions (the API) need not load the engine."""
    segs, g = _segments(body)
    masses = np.array([segs[b].mass for b in BODIES])
    n = len(q)
    tau, tau_s = np.zeros((n, 5)), np.zeros((n, 5))
    zero = np.zeros(5)
    for k in range(n):
        tau[k] = inverse_dynamics_ne(q[k], qd[k], qdd[k], body, m_box, grip)
        tau_s[k] = inverse_dynamics_ne(q[k], zero, zero, body, m_box, grip)
    kin = link_kinematics(q, qd, qdd, body)
    pts = np.transpose(kin["joint_pos"], (2, 1, 0))
    coms = np.transpose(np.stack([kin["body_pos"][b] for b in BODIES], axis=1), (2, 1, 0))
    link = {name: kin["phi"][:, i] for i, name in enumerate(LINKS)}
    phi = np.stack([link["trunk"] if b == "head" else link[b] for b in BODIES], axis=1)
    com = np.einsum("cbn,b->nc", coms, masses) / masses.sum()
    # the box moves with the wrist (its grip offset is constant in the world frame)
    acc = sum(m * np.asarray(kin["body_acc"][b]) for m, b in zip(masses, BODIES)) + m_box * kin["joint_acc"][:, 5, :]
    reaction = acc + np.array([0.0, (masses.sum() + m_box) * g])
    return {"tau": tau, "tau_static": tau_s, "points": pts, "coms": coms, "phi": phi, "com": com,
            "reaction": reaction}
