"""Lagrangian inverse dynamics, seed eqs. (3)–(12): D(q)q̈ + C(q,q̇)q̇ + V(q) = Γ.

Built in closed form for the planar chain (see `_build`): with absolute link angles
φ = A q + φ0 the kinetic energy is K = ½ q̇ᵀ D(q) q̇ with D = Aᵀ M(φ) A (seed eqs. (3)–(4)),
the Coriolis/centrifugal term C(q,q̇)q̇ is eq. (10) worked out by hand (Christoffel symbols of
M(φ) = [a_kl cos(φ_k − φ_l)]), and V(q) = ∂V/∂q (eq. (11)). tests/model/test_dynamics_lagrange.py
checks it against the literal autodiff route D = Σ m Jvᵀ Jv + I Jωᵀ Jω.

Box (seed eq. (12); docs/contract.md, Conventions): a point mass m_box at the wrist, constant orientation, so its load
is τ_box = J_wrist^T m_box (g + a_wrist). The seed used the static weight only; the inertial
part m_box·a_wrist is our documented addition. Including the box in the Lagrangian as a point
mass gives exactly this term, which is how it is built here.

Grip (not in the seed): a box whose centre sits at r = (r_x, r_y) from the wrist (constant in
the world frame, as its orientation is) moves with the wrist, so the Lagrangian above is
unchanged, but the hands must also hold its moment about the wrist, C = r × F with
F = m_box (g ŷ + a_wrist) the force they apply. That moment acts on the forearm, whose angle is
φ_fa = A[4]·q + const, so by virtual work it adds τ_grip = A[4]ᵀ C to the joint torques
(`grip_torques`); the recursive Newton–Euler of model/newton_euler.py, which applies C at the
wrist, is the independent check.

Forward dynamics: q̈ = mass_matrix_box(q, p, m_box)^{-1} (τ − bias(q, q̇, p, m_box));
`mass_matrix(q, p)` is the body alone (m_box = 0).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from liftsim.model.body import BODIES, N_BODY_PARAMS
from liftsim.model.kinematics import _chain_expr, gravity_param, seg_param

_q = ca.SX.sym("q", 5)
_qd = ca.SX.sym("qd", 5)
_qdd = ca.SX.sym("qdd", 5)
_p = ca.SX.sym("p", N_BODY_PARAMS)
_mb = ca.SX.sym("m_box")


# Links of the chain, each with its absolute angle φ_k (kinematics module): the head rides on
# the trunk link; the box is a point mass at the wrist.
LINKS = ("shank", "thigh", "trunk", "upper_arm", "forearm")
_LINK_OF = {"shank": 0, "thigh": 1, "trunk": 2, "head": 2, "upper_arm": 3, "forearm": 4}
# φ = A q + φ0 (kinematics docstring); generalised forces map back by τ = Aᵀ Q_φ.
A = np.array([[-1, 0, 0, 0, 0], [-1, 1, 0, 0, 0], [-1, 1, -1, 0, 0],
              [-1, 1, -1, 1, 0], [-1, 1, -1, 1, 1]], dtype=float)


def _alpha(p, m_box):
    """COM position of body b is Σ_k α_bk u(φ_k); returns [(mass, α row)], inertia per link."""
    L = [seg_param(p, b, "length") for b in LINKS]
    rows = []
    for b in BODIES:
        k_own = _LINK_OF[b]
        k_base = {"head": 3}.get(b, k_own)  # number of full links below the body's base
        alpha = [L[k] if k < k_base else 0 for k in range(5)]
        if b == "head":  # base at the shoulder = top of the trunk, axis along the trunk
            alpha[2] = L[2] + seg_param(p, b, "com")
        else:
            alpha[k_own] = seg_param(p, b, "com")
        rows.append((seg_param(p, b, "mass"), alpha))
    rows.append((m_box, list(L)))  # the box: point mass at the wrist
    inertia = [0] * 5
    for b in BODIES:
        inertia[_LINK_OF[b]] += seg_param(p, b, "inertia")
    return rows, inertia


def _build():
    """Closed form of the seed's Lagrangian for a planar chain in absolute angles φ:
    K = ½ Σ_kl a_kl cos(φ_k − φ_l) φ̇_k φ̇_l (seed eqs. (3)-(4)), V = g Σ_k β_k sin φ_k (eq. (5)),
    so d/dt ∂L/∂φ̇_k − ∂L/∂φ_k = Σ_l a_kl [cos(φ_k−φ_l) φ̈_l + sin(φ_k−φ_l) φ̇_l²] + g β_k cos φ_k,
    with a_kl = Σ_b m_b α_bk α_bl + δ_kl Σ_{b on k} I_b and β_k = Σ_b m_b α_bk."""
    rows, inertia = _alpha(_p, _mb)
    g = gravity_param(_p)
    a = [[sum(m * al[k] * al[l] for m, al in rows) + (inertia[k] if k == l else 0)
          for l in range(5)] for k in range(5)]
    beta = [sum(m * al[k] for m, al in rows) for k in range(5)]
    phi = A @ _q + ca.DM([ca.pi / 2, ca.pi / 2, ca.pi / 2, -ca.pi / 2, -ca.pi / 2])
    phid, phidd = A @ _qd, A @ _qdd
    M = ca.SX(5, 5)
    for k in range(5):
        for l in range(5):
            M[k, l] = a[k][l] * ca.cos(phi[k] - phi[l])
    cor = ca.vertcat(*[sum(a[k][l] * ca.sin(phi[k] - phi[l]) * phid[l] ** 2 for l in range(5) if l != k)
                       for k in range(5)])
    grav = ca.vertcat(*[g * beta[k] * ca.cos(phi[k]) for k in range(5)])
    At = ca.DM(A.T)
    return At @ M @ ca.DM(A), At @ cor, At @ grav, At @ M @ phidd


_Dt, _coriolis, _grav, _Dqdd = _build()
_bias = _coriolis + _grav
_tau = _Dqdd + _bias
_D = ca.substitute(_Dt, _mb, 0)
_K = 0.5 * ca.dot(_qd, _Dt @ _qd)
_joints, _coms, _phis = _chain_expr(_q, _p)
_Vt = sum(seg_param(_p, b, "mass") * gravity_param(_p) * c[1] for b, c in zip(BODIES, _coms)) \
    + _mb * gravity_param(_p) * _joints[5][1]
_Jwr = ca.jacobian(_joints[5], _q)

inverse_dynamics = ca.Function("inverse_dynamics", [_q, _qd, _qdd, _p, _mb], [_tau],
                               ["q", "qd", "qdd", "p", "m_box"], ["tau"])
mass_matrix = ca.Function("mass_matrix", [_q, _p], [_D], ["q", "p"], ["D"])
mass_matrix_box = ca.Function("mass_matrix_box", [_q, _p, _mb], [_Dt], ["q", "p", "m_box"], ["D"])
bias = ca.Function("bias", [_q, _qd, _p, _mb], [_bias], ["q", "qd", "p", "m_box"], ["bias"])
gravity_torques = ca.Function("gravity_torques", [_q, _p, _mb], [_grav], ["q", "p", "m_box"], ["tau_g"])
potential_energy = ca.Function("potential_energy", [_q, _p, _mb], [_Vt], ["q", "p", "m_box"], ["V"])
kinetic_energy = ca.Function("kinetic_energy", [_q, _qd, _p, _mb], [_K], ["q", "qd", "p", "m_box"], ["K"])
wrist_jacobian = ca.Function("wrist_jacobian", [_q, _p], [_Jwr], ["q", "p"], ["J"])

_grip = ca.SX.sym("grip", 2)
_a_wrist = _Jwr @ _qdd + ca.jacobian(_Jwr @ _qd, _q) @ _qd
_F_hands = _mb * (_a_wrist + ca.vertcat(0, gravity_param(_p)))
_C_grip = _grip[0] * _F_hands[1] - _grip[1] * _F_hands[0]
grip_torques = ca.Function("grip_torques", [_q, _qd, _qdd, _p, _mb, _grip], [ca.DM(A[4]) * _C_grip],
                           ["q", "qd", "qdd", "p", "m_box", "grip"], ["tau_grip"])
