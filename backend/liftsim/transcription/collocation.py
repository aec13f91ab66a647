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
from liftsim.problem import capacity as cap
from liftsim.problem import constraints as con
from liftsim.problem import objectives as obj
from liftsim.transcription import mapped
from liftsim.transcription.common import Constraints, Transcription, ik_pairs_lazy

NV = 20  # per node: q, qd, qdd, tau


def _split(x, N):
    x = x[: NV * N]
    X = ca.reshape(x, NV, N) if isinstance(x, (ca.SX, ca.MX)) else np.asarray(x).ravel().reshape(NV, N, order="F")
    return X[0:5, :], X[5:10, :], X[10:15, :], X[15:20, :]


def _node_rows(z, P, capacity: bool = False):
    """The rows of one node z = (q, q̇, q̈, τ): inverse dynamics (19), collision margins (20)-(22),
    box bottom (above the floor), the centre of pressure inside heel and toe (task `balance`),
    TMA (23)."""
    q, qd, qdd, tau = z[0:5], z[5:10], z[10:15], z[15:20]
    return {"id": con.id_residual(q, qd, qdd, tau, P), "collision": con.collision_margins(q, P),
            "floor": con.box_bottom(q, P), "cop": con.centre_of_pressure_rows(q, qd, qdd, tau[0], P),
            "tma": con.tma(q, P), **({"strength": cap.strength_rows(q, qd, tau, P)} if capacity else {})}


def _interval_rows(z0, z1, tau_m, P, h, capacity: bool = False):
    """The rows of one interval [z0, z1] of length h: the exact integration of the linear q̈, inverse
    dynamics at the midpoint of the cubic (torques there, so limits and quadrature see between the
    nodes: closes an odd-even loophole) and seed eq. (17), elevating."""
    q0, qd0, a0 = z0[0:5], z0[5:10], z0[10:15]
    q1, qd1, a1 = z1[0:5], z1[5:10], z1[10:15]
    q_m, qd_m = _midpoint(z0, z1, h)
    return {"integration": ca.vertcat(qd1 - qd0 - h / 2 * (a0 + a1), q1 - q0 - h * qd0 - h**2 / 6 * (2 * a0 + a1)),
            "id_mid": con.id_residual(q_m, qd_m, (a0 + a1) / 2, tau_m, P),
            "elevating": con.elevating(q0, q1, P),  # relaxed above the destination height
            **({"strength_mid": cap.strength_rows(q_m, qd_m, tau_m, P)} if capacity else {})}


def _midpoint(z0, z1, h):
    """q and q̇ of the cubic at the interval's midpoint."""
    q0, qd0, a0, a1 = z0[0:5], z0[5:10], z0[10:15], z1[10:15]
    return q0 + h / 2 * qd0 + h**2 / 48 * (5 * a0 + a1), qd0 + h / 8 * (3 * a0 + a1)


def _end_rows(q0, q1, P):
    return {"wrist": ca.vertcat(con.wrist_residual(q0, P, "start"), con.wrist_residual(q1, P, "end")),  # (18)
            "technique": con.technique_row(q0, P)}  # task `technique`, at lift-off


def _node_cost(z, P, s):
    return obj.running_cost(z[15:20], z[10:15], P, z[0:5], s)


def _midpoint_cost(z0, z1, tau_m, P, h, s):
    return obj.running_cost(tau_m, (z0[10:15] + z1[10:15]) / 2, P, _midpoint(z0, z1, h)[0], s)


def _stages(tma_constraint: bool, capacity: bool = False) -> tuple[mapped.Stage, mapped.Stage, mapped.Stage]:
    """Node, interval and ends as mapped stages. Per-instance numbers: c = (quadrature weight,
    normalised time) at a node, c = (1/(N-1), quadrature weight, normalised time of the midpoint)
    on an interval (h = T/(N-1))."""
    node = mapped.Stage("colloc_node", NV, 2, ("id", "collision", "floor", "cop") + (("tma",) if tma_constraint else ())
                        + (("strength",) if capacity else ()),
                        lambda w, P, c: _node_rows(w, P, capacity), lambda w, P, c: c[0] * _node_cost(w, P, c[1]))

    def interval_rows(w, P, c):
        return _interval_rows(w[0:NV], w[NV:2 * NV], w[2 * NV:], P, con.param(P, "duration") * c[0], capacity)

    def interval_cost(w, P, c):
        return c[1] * _midpoint_cost(w[0:NV], w[NV:2 * NV], w[2 * NV:], P, con.param(P, "duration") * c[0], c[2])

    interval = mapped.Stage("colloc_interval", 2 * NV + 5, 3,
                            ("integration", "id_mid", "elevating") + (("strength_mid",) if capacity else ()),
                            interval_rows, interval_cost)
    ends = mapped.Stage("colloc_ends", 10, 1, ("wrist", "technique"), lambda w, P, c: _end_rows(w[0:5], w[5:10], P))
    return node, interval, ends


def _flat(x, P, N, tma_constraint, capacity=False):
    """The rows as (rows, instances) matrices of mapped stages (mapped.MappedNLP); Simpson's rule
    (10/T)·Σ h/6 (L_k + 4 L_mid + L_k+1) as per-instance weights 10/(6(N−1))·(1, 2, …, 2, 1) and 4·that."""
    node, interval, ends = _stages(tma_constraint, capacity)
    k = np.arange(N)
    w = 10.0 / (6.0 * (N - 1))
    z = NV * k[None, :] + np.arange(NV)[:, None]  # (20, N) indices of each node's variables
    tm = NV * N + 5 * np.arange(N - 1)[None, :] + np.arange(5)[:, None]
    ends_idx = np.r_[np.arange(5), NV * (N - 1) + np.arange(5)][:, None]
    return mapped.MappedNLP(x, P, [
        (node, z, np.vstack([np.where((k == 0) | (k == N - 1), w, 2 * w), k / (N - 1)])),
        (interval, np.vstack([z[:, :-1], z[:, 1:], tm]),
         np.vstack([np.full(N - 1, 1.0 / (N - 1)), np.full(N - 1, 4 * w), (k[:-1] + 0.5) / (N - 1)])),
        (ends, ends_idx, np.zeros((1, 1)))])


def _unrolled(x, P, N, tma_constraint, capacity=False):
    """The same rows and cost written out node by node on SX symbols (the build grows with N)."""
    Z = ca.reshape(x[: NV * N], NV, N)
    TM = ca.reshape(x[NV * N:], 5, N - 1)
    T = con.param(P, "duration")
    h = T / (N - 1)
    nodes = [_node_rows(Z[:, k], P, capacity) for k in range(N)]
    intervals = [_interval_rows(Z[:, k], Z[:, k + 1], TM[:, k], P, h, capacity) for k in range(N - 1)]
    blocks = {b: [r[b] for r in rows] for rows in (nodes, intervals) for b in rows[0]}
    blocks.update(_end_rows(Z[0:5, 0], Z[0:5, N - 1], P))
    L = [_node_cost(Z[:, k], P, k / (N - 1)) for k in range(N)]
    Lm = [_midpoint_cost(Z[:, k], Z[:, k + 1], TM[:, k], P, h, (k + 0.5) / (N - 1)) for k in range(N - 1)]
    f = (10 / T) * sum(h / 6 * (L[k] + 4 * Lm[k] + L[k + 1]) for k in range(N - 1))
    return blocks, f


class Collocation(Transcription):
    """Direct collocation on N uniform nodes. Keyword construction: `n_nodes`, `tma_constraint`;
    `flat` (default) maps one node's, one interval's and the ends' Functions and their derivatives
    over the grid (transcription/mapped.py); `flat=False` writes every node out on SX symbols:
    the same NLP, kept to compare the two (tests/transcription, bench/bench_build.py)."""

    kind = "collocation"

    def __init__(self, *, n_nodes: int, tma_constraint: bool = False, flat: bool = True, capacity: bool = False):
        t0 = time.perf_counter()
        N = self.n_nodes = n_nodes
        sym = ca.MX if flat else ca.SX
        x = sym.sym("x", NV * N + 5 * (N - 1))  # node states, then interval-midpoint torques
        P = sym.sym("P", con.N_PARAMS)
        if flat:
            nlp = _flat(x, P, N, tma_constraint, capacity)
            blocks, f = nlp.blocks, nlp.f
        else:
            blocks, f = _unrolled(x, P, N, tma_constraint, capacity)
        g = Constraints()  # the row order every solve, refine.py and result.py rely on
        g.add("integration", blocks["integration"], 0.0, 0.0)
        g.add("id", blocks["id"], 0.0, 0.0)  # (19)
        g.add("elevating", blocks["elevating"], 0.0, np.inf)
        g.add("collision", blocks["collision"], con.clearance_lower_bounds(N), np.inf)  # (20)-(22), and the surfaces
        g.add("floor", blocks["floor"], lambda rt, ctx: -rt.body.ankle_height, np.inf)  # the box stays above the floor
        g.add("cop", blocks["cop"], lambda rt, ctx: con.balance_lower_bound(rt), np.inf)  # task `balance`, at the nodes
        g.add("id_mid", blocks["id_mid"], 0.0, 0.0)
        g.add("wrist", blocks["wrist"], 0.0, 0.0)
        if tma_constraint:
            g.add("tma", blocks["tma"], lambda rt, ctx: rt.body.heel_x, lambda rt, ctx: rt.body.toe_x)
        g.add("technique", blocks["technique"], -np.inf, 0.0)
        if capacity:  # the subject's strength on the active torque at nodes and midpoints (problem/capacity.py)
            g.add("strength", blocks["strength"], lambda rt, ctx: cap.strength_row_lower(rt), np.inf)
            g.add("strength_mid", blocks["strength_mid"], lambda rt, ctx: cap.strength_row_lower(rt), np.inf)
        self.x_blocks = {"nodes": slice(0, x.shape[0])}
        options = nlp.derivative_options(g.g(), g.slices()) if flat else None
        self._compile(f"colloc{N}" + ("_tma" if tma_constraint else "") + ("" if flat else "_unrolled")
                      + ("_capacity" if capacity else ""),
                      x, P, f, g, options=options, t0=t0)

    def variable_bounds(self, rt):
        N = self.n_nodes
        (lo_q, hi_q), (lo_t, hi_t) = (rt.rom_lo, rt.rom_hi), cap.net_torque_bounds(rt)
        big = np.full(5, 1e3)
        lb = np.concatenate([lo_q, -big, -big * 10, lo_t])
        ub = np.concatenate([hi_q, big, big * 10, hi_t])
        lbx, ubx = np.r_[np.tile(lb, N), np.tile(lo_t, N - 1)], np.r_[np.tile(ub, N), np.tile(hi_t, N - 1)]
        for k, which in ((0, "start"), (N - 1, "end")):  # zero end velocities; observed postures
            lbx[NV * k + 5: NV * k + 10] = 0.0
            ubx[NV * k + 5: NV * k + 10] = 0.0
            lbx[NV * k: NV * k + 5], ubx[NV * k: NV * k + 5] = rt.end_bounds(which)
        # task `postures.during`: a frame is held at the node nearest its time (problem/observed.py)
        s_frames = np.asarray(rt.P[con.PARAM_INDEX["frames"]], dtype=float)
        for i in range(len(s_frames)):
            if rt.frame_lo is not None and np.isfinite(rt.frame_lo[i]).any():
                k = int(round(s_frames[i] * (N - 1)))
                lbx[NV * k: NV * k + 5] = np.maximum(lbx[NV * k: NV * k + 5], rt.frame_lo[i])
                ubx[NV * k: NV * k + 5] = np.minimum(ubx[NV * k: NV * k + 5], rt.frame_hi[i])
        return lbx, ubx

    def initial_guess(self, rt):
        """IK start/end postures joined by a smoothstep (zero end velocities), τ from ID."""
        Tn = rt.duration
        for qs, qe in ik_pairs_lazy(rt):
            d = (qe - qs)[None, :]

            def smoothstep(t, qs=qs, d=d):
                s = (np.asarray(t, dtype=float) / Tn)[:, None]
                return qs[None, :] + d * (3 * s**2 - 2 * s**3), d * (6 * s - 6 * s**2) / Tn, d * (6 - 12 * s) / Tn**2

            yield self.guess_from(rt, smoothstep)

    def guess_from(self, rt, motion) -> np.ndarray:
        """The design vector of a motion given as `motion(t)` → (q, q̇, q̈), each (len(t), 5): its
        states at the nodes, and τ from inverse dynamics at the nodes and at the intervals'
        midpoints (of the grid's cubic, so the midpoint rows hold to rounding)."""
        N, Tn = self.n_nodes, rt.duration
        p_body, m_box = rt.p_body, rt.task.box.mass
        q, qd, qdd = (np.asarray(v, dtype=float) for v in motion(np.linspace(0.0, Tn, N)))
        tau = np.asarray(inverse_dynamics.map(N)(q.T, qd.T, qdd.T, p_body, m_box)).T
        h_n = Tn / (N - 1)
        a0, a1 = qdd[:-1], qdd[1:]
        q_m = q[:-1] + h_n / 2 * qd[:-1] + h_n**2 / 48 * (5 * a0 + a1)
        qd_m = qd[:-1] + h_n / 8 * (3 * a0 + a1)
        tau_m = np.asarray(inverse_dynamics.map(N - 1)(q_m.T, qd_m.T, ((a0 + a1) / 2).T, p_body, m_box)).T
        return np.r_[np.hstack([q, qd, qdd, tau]).ravel(), tau_m.ravel()]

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
