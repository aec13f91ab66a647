"""Direct collocation on a uniform grid (an addition to the seed; task.transcription.n_nodes).

Variables at each node k: q_k, q̇_k, q̈_k, τ_k. q̈ is piecewise linear in time and integrated
exactly, so q is a piecewise cubic (C², since q̈ is continuous):
    q̇_{k+1} = q̇_k + h/2 (a_k + a_{k+1}),   q_{k+1} = q_k + h q̇_k + h²/6 (2 a_k + a_{k+1}).
The dense trajectory is sampled from that polynomial. Zero end velocities (start and end at
rest); the seed's constraints at every node; objective: trapezoid quadrature of the running
cost (Simpson, with interval-midpoint torques as variables held to inverse dynamics of the
cubic there, so torque limits hold at the midpoints too), ×(10/T) so its magnitude matches the paper transcription's 10-node sum (14-B vs 14-A).
"""

from __future__ import annotations

import time

import casadi as ca
import numpy as np

from liftsim.model.dynamics import inverse_dynamics
from liftsim.problem import constraints as con
from liftsim.problem import objectives as obj
from liftsim.transcription.common import Constraints, Transcription, ik_pairs_lazy

NV = 20  # per node: q, qd, qdd, tau


def _split(x, N):
    x = x[: NV * N]
    X = ca.reshape(x, NV, N) if isinstance(x, (ca.SX, ca.MX)) else np.asarray(x).ravel().reshape(NV, N, order="F")
    return X[0:5, :], X[5:10, :], X[10:15, :], X[15:20, :]


class Collocation(Transcription):
    """Direct collocation on N uniform nodes. Keyword construction: `n_nodes`, `tma_constraint`."""

    kind = "collocation"

    def __init__(self, *, n_nodes: int, tma_constraint: bool = False):
        t0 = time.perf_counter()
        N = self.n_nodes = n_nodes
        x = ca.SX.sym("x", NV * N + 5 * (N - 1))  # node states, then interval-midpoint torques
        P = ca.SX.sym("P", con.N_PARAMS)
        Q, QD, QDD, TAU = _split(x, N)
        T = con.param(P, "duration")
        h = T / (N - 1)
        TAU_MID = ca.reshape(x[NV * N:], 5, N - 1)
        tau_mid = [TAU_MID[:, k] for k in range(N - 1)]
        integration, id_mid, elevating, q_mid = [], [], [], []
        for k in range(N - 1):
            a0, a1 = QDD[:, k], QDD[:, k + 1]
            # the interval midpoint, from the cubic itself: torques there by inverse dynamics, so
            # limits and quadrature see between the nodes (closes an odd-even loophole)
            q_m = Q[:, k] + h / 2 * QD[:, k] + h**2 / 48 * (5 * a0 + a1)
            qd_m = QD[:, k] + h / 8 * (3 * a0 + a1)
            id_mid.append(con.id_residual(q_m, qd_m, (a0 + a1) / 2, tau_mid[k], P))
            q_mid.append(q_m)
            integration.append(QD[:, k + 1] - QD[:, k] - h / 2 * (a0 + a1))
            integration.append(Q[:, k + 1] - Q[:, k] - h * QD[:, k] - h**2 / 6 * (2 * a0 + a1))
            # seed eq. (17): elevating
            elevating.append(con.wrist_height(Q[:, k + 1], P) - con.wrist_height(Q[:, k], P))
        g = Constraints()
        g.add("integration", integration, 0.0, 0.0)
        g.add("id", [con.id_residual(Q[:, k], QD[:, k], QDD[:, k], TAU[:, k], P) for k in range(N)], 0.0, 0.0)  # (19)
        g.add("elevating", elevating, 0.0, np.inf)
        g.add("collision", [con.collision_margins(Q[:, k], P) for k in range(N)], 0.0, np.inf)  # eqs. (20)-(22)
        g.add("floor", [con.box_bottom(Q[:, k], P) for k in range(N)],  # the box stays above the floor
              lambda rt, ctx: -rt.body.ankle_height, np.inf)
        g.add("id_mid", id_mid, 0.0, 0.0)
        g.add("wrist", [con.wrist_residual(Q[:, 0], P, "start"), con.wrist_residual(Q[:, N - 1], P, "end")], 0.0, 0.0)
        if tma_constraint:
            g.add("tma", [con.tma(Q[:, k], P) for k in range(N)], lambda rt, ctx: rt.body.heel_x,
                  lambda rt, ctx: rt.body.toe_x)
        g.add("technique", con.technique_row(Q[:, 0], P), -np.inf, 0.0)  # task `technique`, at lift-off
        L = [obj.running_cost(TAU[:, k], QDD[:, k], P, Q[:, k]) for k in range(N)]
        Lm = [obj.running_cost(tau_mid[k], (QDD[:, k] + QDD[:, k + 1]) / 2, P, q_mid[k]) for k in range(N - 1)]
        # Simpson quadrature of the running cost on each interval
        f = (10 / T) * sum(h / 6 * (L[k] + 4 * Lm[k] + L[k + 1]) for k in range(N - 1))
        self.x_blocks = {"nodes": slice(0, x.shape[0])}
        self._compile(f"colloc{N}" + ("_tma" if tma_constraint else ""), x, P, f, g, t0=t0)

    def variable_bounds(self, rt):
        N = self.n_nodes
        lo_q, hi_q, lo_t, hi_t = rt.rom_lo, rt.rom_hi, rt.torque_lo, rt.torque_hi
        big = np.full(5, 1e3)
        lb = np.concatenate([lo_q, -big, -big * 10, lo_t])
        ub = np.concatenate([hi_q, big, big * 10, hi_t])
        lbx, ubx = np.r_[np.tile(lb, N), np.tile(lo_t, N - 1)], np.r_[np.tile(ub, N), np.tile(hi_t, N - 1)]
        for k, which in ((0, "start"), (N - 1, "end")):  # zero end velocities; observed postures
            lbx[NV * k + 5: NV * k + 10] = 0.0
            ubx[NV * k + 5: NV * k + 10] = 0.0
            lbx[NV * k: NV * k + 5], ubx[NV * k: NV * k + 5] = rt.end_bounds(which)
        return lbx, ubx

    def initial_guess(self, rt):
        """IK start/end postures joined by a smoothstep (zero end velocities), τ from ID."""
        N = self.n_nodes
        Tn = rt.duration
        s = np.linspace(0.0, 1.0, N)
        p_body, m_box = rt.p_body, rt.task.box.mass
        for qs, qe in ik_pairs_lazy(rt):
            d = (qe - qs)[None, :]
            q = qs[None, :] + d * (3 * s**2 - 2 * s**3)[:, None]
            qd = d * (6 * s - 6 * s**2)[:, None] / Tn
            qdd = d * (6 - 12 * s)[:, None] / Tn**2
            tau = np.asarray(inverse_dynamics.map(N)(q.T, qd.T, qdd.T, p_body, m_box)).T
            h_n = Tn / (N - 1)
            a0, a1 = qdd[:-1], qdd[1:]
            q_m = q[:-1] + h_n / 2 * qd[:-1] + h_n**2 / 48 * (5 * a0 + a1)
            qd_m = qd[:-1] + h_n / 8 * (3 * a0 + a1)
            tau_m = np.asarray(inverse_dynamics.map(N - 1)(q_m.T, qd_m.T, ((a0 + a1) / 2).T, p_body, m_box)).T
            yield np.r_[np.hstack([q, qd, qdd, tau]).ravel(), tau_m.ravel()]

    def node_times(self, x, P):
        return np.linspace(0.0, float(P[con.PARAM_INDEX["duration"]][0]), self.n_nodes)

    def node_states(self, x, P):
        q, _, _, tau = _split(x, self.n_nodes)
        return q.T, tau.T

    def dense(self, x, P, t):
        N = self.n_nodes
        q, qd, a, _ = (m.T for m in _split(x, N))
        Tn = float(P[con.PARAM_INDEX["duration"]][0])
        hn = Tn / (N - 1)
        t = np.clip(np.asarray(t, dtype=float), 0.0, Tn)
        k = np.minimum((t / hn).astype(int), N - 2)
        s = (t - k * hn)[:, None]
        da = (a[k + 1] - a[k]) / hn
        qq = q[k] + qd[k] * s + a[k] * s**2 / 2 + da * s**3 / 6
        qqd = qd[k] + a[k] * s + da * s**2 / 2
        qqdd = a[k] + da * s
        return qq, qqd, qqdd
