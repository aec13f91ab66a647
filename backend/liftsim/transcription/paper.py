"""The seed's transcription (seed §3): 5 spline control points per joint, 10 time sequences.

Each joint profile q_i(t) is the clamped cubic spline through 5 control points at evenly spaced
times, the first at t = 0 and the last at t = T, with zero end velocities (the lift starts and
ends at rest). q, q̇, q̈ are linear in the control points, so the spline basis is precomputed in
normalised time s = t/T ∈ [0, 1] and scaled by T (q̇ by 1/T, q̈ by 1/T²; T is a parameter).
Design variables: 25 control points + 50 torques at the 10 time sequences t_j = jT/9 = 75
(seed §3). Inverse dynamics is the equality constraint (19) at each time sequence.
Torque limits are bounds on the torque variables, i.e. hold at the 10 sequences only (as in the
seed); `Paper(dense_limits=True)` (task `limit_checks: "dense"`) also bounds the
inverse-dynamics torque and q, and imposes the body–box collision, at 3 check times inside each
interval, with the same 75 variables; `Paper(n_slots=n)` has n check slots whose times are
parameters (limit_checks "adaptive", liftsim.refine); `Paper(capacity=True)` adds the subject's
strength rows (problem/capacity.py) wherever limits are checked. The rows and cost at each time are calls of
small SX Functions whose derivatives are taken per call (transcription/local.py).
"""

from __future__ import annotations

import time
from functools import lru_cache

import casadi as ca
import numpy as np

from liftsim.problem import capacity as cap
from liftsim.problem import constraints as con
from liftsim.problem import objectives as obj
from liftsim.problem.clearance import SURFACE_ENDS, clearance_rows
from liftsim.result import evaluate_task
from liftsim.transcription.common import Constraints, Transcription, ik_pairs_lazy, via_postures
from liftsim.transcription.local import LocalCalls

N_CONTROL = 5
N_SEQUENCES = 10
CHECKS_PER_INTERVAL = 3  # limit_checks "dense": extra torque/ROM/collision check times per interval
# check-slot margins (limit_checks "adaptive"): torque 0.2 % inside its limit, angle 0.05° inside
# its range, 0.5 mm of clearance, the centre of pressure 0.5 mm further inside its bound
SLOT_MARGINS = (2e-3, np.radians(0.05), 5e-4, 5e-4)
# the check-slot solvers re-solve from a converged solution and its multipliers: barrier and
# pushes chosen on 20 random-suite lifts and the two posture-check lifts, checked on 20 others
# (docs/engine.md, "Speed"; mu_init 1e-5 and pushes 1e-6 before)
# the node-only NLP (limit_checks "adaptive" first solves and "nodes") from an IK guess: its
# converged solves on the floor-to-bench variants and the random-suite lifts take fewer
# (bench/bench_variants.py, CHANGELOG.md); a guess still going at this budget is given up for the
# next one rather than run to Ipopt's default
# No residual check of each search direction's linear solve (Ipopt's options reference,
# coin-or.github.io/Ipopt/OPTIONS.html, fast_step_computation) for the paper transcription's
# solvers: their KKT systems are small and MUMPS solves them accurately enough that the
# floor-to-bench variants' motions are the same to rounding, for less time per iteration. Not for
# the collocation grids: there it moved the local optima a continuation reaches
# (bench/bench_round_options.py, "residual checked"; CHANGELOG.md)
FAST_STEP = {"ipopt.fast_step_computation": "yes"}
NODE_ONLY_OPTIONS = {"ipopt.max_iter": 150, **FAST_STEP}
# METIS ordering in MUMPS for the slot solvers: each slot row couples all 25 control points,
# and on their KKT systems METIS factorises in less CPU than MUMPS's automatic choice
# with the same iterations (bench/bench_orderings.py); the node-only solver keeps the
# automatic choice, with which it takes fewer iterations
# A round starts at the previous optimum with its new slot rows broken; there Ipopt's filter line
# search rejected trial step after trial step and the iterates crept, several backtracks each,
# until its watchdog let a step through. accept_after_max_steps 1 (Ipopt's options reference,
# coin-or.github.io/Ipopt/OPTIONS.html, "Line Search") accepts the trial point after one
# backtrack. A round still converges to Ipopt's tolerances and is checked on every sample after
# it, so what can change is which local optimum a round reaches, not whether the motion holds the
# limits (bench/bench_round_options.py, "filter held"; CHANGELOG.md, "Rounds that no longer creep")
SLOT_WARM_START_OPTIONS = {"ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-4,
                           "ipopt.warm_start_bound_push": 1e-4, "ipopt.warm_start_mult_bound_push": 1e-4,
                           "ipopt.warm_start_slack_bound_push": 1e-4, "ipopt.mumps_pivot_order": 5,
                           "ipopt.accept_after_max_steps": 1, **FAST_STEP}
# a round that has not converged in refine.ROUND_MAX_ITER iterations is solved again from the same
# start with a larger barrier and pushes: far from the previous solution (a box that must go round
# a corner it went through) μ₀ = 10⁻⁴ holds the iterates at the old active set; on the
# floor-to-bench variant with such a round the retry reaches the same solution in far fewer
# iterations (CHANGELOG.md)
SLOT_RETRY_OPTIONS = {**SLOT_WARM_START_OPTIONS, "ipopt.mu_init": 1e-2, "ipopt.warm_start_bound_push": 1e-2,
                      "ipopt.warm_start_mult_bound_push": 1e-2, "ipopt.warm_start_slack_bound_push": 1e-2}
KNOTS = np.linspace(0.0, 1.0, N_CONTROL)
_H = KNOTS[1] - KNOTS[0]


def _knot_slopes() -> np.ndarray:
    """(5, 5) S with knot slopes m = S y of the clamped cubic spline (m_0 = m_4 = 0; interior
    C² conditions m_{i−1} + 4 m_i + m_{i+1} = 3 (y_{i+1} − y_{i−1}) / h). Own code rather than
    scipy.interpolate, whose import alone is a large part of a cold start."""
    n = N_CONTROL
    A = np.zeros((n - 2, n - 2))
    R = np.zeros((n - 2, n))
    for i in range(1, n - 1):
        A[i - 1, i - 1] = 4.0
        if i > 1:
            A[i - 1, i - 2] = 1.0
        if i < n - 2:
            A[i - 1, i] = 1.0
        R[i - 1, i + 1], R[i - 1, i - 1] = 3.0 / _H, -3.0 / _H
    S = np.zeros((n, n))
    S[1:-1] = np.linalg.solve(A, R)
    return S


_SLOPES = _knot_slopes()


_BASES: dict[tuple[bytes, int], np.ndarray] = {}


def spline_basis(s: np.ndarray, order: int) -> np.ndarray:
    """(len(s), 5) matrix B with q^(order)(s) = B @ control_points (normalised time s ∈ [0, 1];
    cubic Hermite pieces with the clamped spline's knot slopes). The bases of the sample grids
    every solve uses again (the check and result samples) are kept."""
    s = np.atleast_1d(np.asarray(s, dtype=float))
    key = (s.tobytes(), order)
    if key not in _BASES:
        if len(_BASES) > 256:
            _BASES.clear()
        _BASES[key] = _spline_basis(s, order)
        _BASES[key].flags.writeable = False
    return _BASES[key]


def _spline_basis(s: np.ndarray, order: int) -> np.ndarray:
    i = np.clip(np.floor(s / _H).astype(int), 0, N_CONTROL - 2)
    t = (s - KNOTS[i]) / _H
    if order == 0:
        h = [2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2]
    elif order == 1:
        h = [6 * t**2 - 6 * t, 3 * t**2 - 4 * t + 1, -6 * t**2 + 6 * t, 3 * t**2 - 2 * t]
    elif order == 2:
        h = [12 * t - 6, 6 * t - 4, -12 * t + 6, 6 * t - 2]
    else:
        raise ValueError("order must be 0, 1 or 2")
    scale = _H ** -order
    B = np.zeros((len(s), N_CONTROL))
    rows = np.arange(len(s))
    B[rows, i] += h[0] * scale
    B[rows, i + 1] += h[2] * scale
    B += (h[1] * _H * scale)[:, None] * _SLOPES[i] + (h[3] * _H * scale)[:, None] * _SLOPES[i + 1]
    return B


@lru_cache
def frame_basis_function() -> ca.Function:
    """s ↦ the row B(s) (1 × 5) with q(s) = C B(s)ᵀ, for a normalised time s that is an NLP
    parameter (the `postures.during` frames: problem/constraints.py "frames"): the pieces of
    `spline_basis` (order 0), chosen by the interval s lies in."""
    s = ca.SX.sym("s")
    row = ca.SX.zeros(1, N_CONTROL)
    for i in reversed(range(N_CONTROL - 1)):  # the last interval first: the innermost if_else is interval 0
        t = (s - KNOTS[i]) / _H
        h = [2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t, -2 * t**3 + 3 * t**2, t**3 - t**2]
        piece = ca.SX.zeros(1, N_CONTROL)
        piece[i] += h[0]
        piece[i + 1] += h[2]
        piece += h[1] * _H * ca.DM(_SLOPES[i]).T + h[3] * _H * ca.DM(_SLOPES[i + 1]).T
        row = piece if i == N_CONTROL - 2 else ca.if_else(s < KNOTS[i + 1], piece, row)
    return ca.Function("paper_frame_basis", [s], [row], ["s"], ["B"])


def _unpack(x):
    C = ca.reshape(x[: 5 * N_CONTROL], 5, N_CONTROL)  # column k = posture at knot k
    TAU = ca.reshape(x[5 * N_CONTROL:], 5, N_SEQUENCES)  # column j = torques at t_j
    return C, TAU


NODE_OUTPUTS = ("id", "collision", "box_bottom", "wrist", "cop", "tma")


@lru_cache
def node_function(tma_constraint: bool) -> ca.Function:
    """The rows at one time sequence, as one SX Function with named outputs (one per process,
    called per node so that derivatives stay node-local: transcription/local.py): the ID residual
    (5), the clearances (constraints.CLEARANCES), the box bottom (1), the wrist x, y (2), the
    centre of pressure's distances inside heel and toe (2, task `balance`)[, the TMA (1)]."""
    q, qd, qdd, tau = (ca.SX.sym(n, 5) for n in ("q", "qd", "qdd", "tau"))
    P = ca.SX.sym("P", con.N_PARAMS)
    out = {"id": con.id_residual(q, qd, qdd, tau, P),  # seed eq. (19)
           "collision": con.collision_margins(q, P),  # seed eqs. (20)-(22)
           "box_bottom": con.box_bottom(q, P),
           "wrist": con.wrist_residual(q, P, "start") + con.param(P, "start"),  # wrist position
           "cop": con.centre_of_pressure_rows(q, qd, qdd, tau[0], P),  # task `balance`
           "tma": con.tma(q, P) if tma_constraint else ca.SX(0, 1)}
    return ca.Function("paper_node", [q, qd, qdd, tau, P], [out[k] for k in NODE_OUTPUTS],
                       ["q", "qd", "qdd", "tau", "P"], list(NODE_OUTPUTS))


@lru_cache
def _cost_function() -> ca.Function:
    """The running cost at one time sequence of normalised time s (seed eq. (14-B), weighted and
    normalised), apart from the rows so that the objective's derivatives see only it."""
    q, qdd, tau = (ca.SX.sym(n, 5) for n in ("q", "qdd", "tau"))
    P, s = ca.SX.sym("P", con.N_PARAMS), ca.SX.sym("s")
    return ca.Function("paper_cost", [q, qdd, tau, P, s], [obj.running_cost(tau, qdd, P, q, s)],
                       ["q", "qdd", "tau", "P", "s"], ["cost"])


@lru_cache
def _elevating_function() -> ca.Function:
    """seed eq. (17) between two consecutive time sequences (constraints.elevating), as SX."""
    q_prev, q_next, P = ca.SX.sym("q_prev", 5), ca.SX.sym("q_next", 5), ca.SX.sym("P", con.N_PARAMS)
    return ca.Function("paper_elevating", [q_prev, q_next, P], [con.elevating(q_prev, q_next, P)],
                       ["q_prev", "q_next", "P"], ["elevating"])


def check_times_normalised(per_interval: int = CHECKS_PER_INTERVAL) -> np.ndarray:
    """Normalised check times strictly inside each interval between the time sequences:
    (j + k/(per_interval+1)) / 9 for j = 0..8, k = 1..per_interval (27 for 3 per interval)."""
    frac = np.arange(1, per_interval + 1) / (per_interval + 1)
    return ((np.arange(N_SEQUENCES - 1)[:, None] + frac[None, :]) / (N_SEQUENCES - 1)).ravel()


@lru_cache
def _check_function() -> ca.Function:
    """At one check time, as SX: inverse-dynamics torque (seed eq. (19)) / torque scale, the
    smooth collision margins (seed eqs. (20)-(22), as at the sequences) and the centre-of-pressure
    rows (task `balance`, with the inverse-dynamics ankle torque), named outputs; one per
    process."""
    q, qd, qdd = (ca.SX.sym(n, 5) for n in ("q", "qd", "qdd"))
    P = ca.SX.sym("P", con.N_PARAMS)
    tau = con.joint_torques(q, qd, qdd, P)
    return ca.Function("paper_check", [q, qd, qdd, P],
                       [tau / con.param(P, "tau_scale"), con.collision_margins(q, P),
                        con.centre_of_pressure_rows(q, qd, qdd, tau[0], P)],
                       ["q", "qd", "qdd", "P"], ["torque_scaled", "collision", "cop"])


@lru_cache
def _strength_function(at_check: bool) -> ca.Function:
    """capacity "held" (problem/capacity.py): the subject's strength rows at a time sequence
    (given its torque variables) or at a check time (the inverse-dynamics torque there)."""
    q, qd, qdd, tau = (ca.SX.sym(n, 5) for n in ("q", "qd", "qdd", "tau"))
    P = ca.SX.sym("P", con.N_PARAMS)
    if at_check:
        return ca.Function("paper_strength_check", [q, qd, qdd, P],
                           [cap.strength_rows(q, qd, con.joint_torques(q, qd, qdd, P), P)],
                           ["q", "qd", "qdd", "P"], ["strength"])
    return ca.Function("paper_strength", [q, qd, tau, P], [cap.strength_rows(q, qd, tau, P)],
                       ["q", "qd", "tau", "P"], ["strength"])


def _strength_checks(local, C, T, P, basis_rows):
    """The strength rows at check times given by spline-basis rows (as `_limit_checks`)."""
    B0, B1, B2 = basis_rows
    Q, QD, QDD = C @ B0, C @ B1 / T, C @ B2 / T**2
    fn = _strength_function(True)
    return [local(fn, q=Q[:, j], qd=QD[:, j], qdd=QDD[:, j], P=P)["strength"] for j in range(Q.shape[1])]


def _limit_checks(local, C, T, P, basis_rows):
    """Torque-limit, ROM, collision and centre-of-pressure blocks at check times given by
    spline-basis rows: `basis_rows` = (B0, B1, B2), each 5 × n (numbers or parameters)."""
    B0, B1, B2 = basis_rows
    Q, QD, QDD = C @ B0, C @ B1 / T, C @ B2 / T**2
    chk = _check_function()
    outs = [local(chk, q=Q[:, j], qd=QD[:, j], qdd=QDD[:, j], P=P) for j in range(Q.shape[1])]
    return Q, [o["torque_scaled"] for o in outs], [o["collision"] for o in outs], [o["cop"] for o in outs]


def _scaled_torque_limits(rt) -> tuple[np.ndarray, np.ndarray]:
    """Net-torque limits over the torque scale (= P["tau_scale"]), as the ID rows are scaled
    (free where the subject's strength rows hold the torque: problem/capacity.py)."""
    lo, hi = cap.net_torque_bounds(rt)
    return lo / rt.torque_scale, hi / rt.torque_scale


def _slot_bound(value, free_value, rows_per_slot: int, n_slots: int):
    """A slot block's bound: `value(rt)` for the slots in use, `free_value` for the others."""
    def bound(rt, ctx):
        used = np.repeat(np.arange(n_slots) < ctx.get("n_active_slots", 0), rows_per_slot)
        return np.where(used, np.tile(value(rt), n_slots), free_value)
    return bound


def _slot_clearance_bound(margin_m: float, n_slots: int, rows: tuple[int, ...]):
    """The collision slots' lower bound on clearance rows `rows`: `margin_m` for the box against
    the body; the surface rows as at a node at the slot's time (constraints.clearance_lower_bounds_at:
    their own smoothing keeps them about 1 mm clear, no margin added); free for the slots not in use."""
    nb = len(con.COLLISION_SEGMENTS)

    def bound(rt, ctx):
        times = np.asarray(ctx.get("slot_times_s", ()), dtype=float)
        lb = np.full((n_slots, con.N_CLEARANCES), -np.inf)
        lb[: len(times)] = con.clearance_lower_bounds_at(times / rt.duration)
        lb[: len(times), :nb] = margin_m
        return lb[:, rows].ravel()
    return bound


class Paper(Transcription):
    """The seed's NLP (seed §3). Keyword construction: `tma_constraint` (heel ≤ TMA ≤ toe at the
    sequences), `dense_limits` (limit_checks "dense"), `n_slots` (limit_checks "adaptive")."""

    kind = "paper"
    n_nodes = N_SEQUENCES

    def __init__(self, *, tma_constraint: bool = False, dense_limits: bool = False, n_slots: int = 0,
                 capacity: bool = False, retry: bool = False, surface_ends: tuple[str, ...] = SURFACE_ENDS):
        t0 = time.perf_counter()
        self.n_slots = n_slots
        # a check slot carries the clearance rows of the surfaces that are obstacles in its tasks
        # only (`surface_ends`; clearance.obstacle_ends): the others hold the inactive region and
        # never bind, and each row costs every iteration (docs/transcriptions.md). The rows at the
        # time sequences stay, every one: the barrier terms of those left out would steer the
        # solve, and some motions moved (CHANGELOG.md)
        self.slot_clearance_rows = clearance_rows(surface_ends)
        self._s_check = check_times_normalised() if dense_limits else None
        x = ca.MX.sym("x", 5 * N_CONTROL + 5 * N_SEQUENCES)
        P = ca.MX.sym("P", con.N_PARAMS)
        S = ca.MX.sym("S", 15 * n_slots)
        C, TAU = _unpack(x)
        T = con.param(P, "duration")
        s_nodes = np.linspace(0.0, 1.0, N_SEQUENCES)
        B0, B1, B2 = (spline_basis(s_nodes, k) for k in range(3))
        Q = C @ ca.sparsify(ca.DM(B0.T))  # 5 x 10: column j = q(t_j); exact zeros kept out of the sparsity
        QD = C @ ca.sparsify(ca.DM(B1.T)) / T
        QDD = C @ ca.sparsify(ca.DM(B2.T)) / T**2
        node = node_function(tma_constraint)
        local = LocalCalls(x)
        outs = [local(node, q=Q[:, j], qd=QD[:, j], qdd=QDD[:, j], tau=TAU[:, j], P=P) for j in range(N_SEQUENCES)]
        wrist = ca.horzcat(*[o["wrist"] for o in outs])

        g = Constraints()
        g.add("id", [o["id"] for o in outs], 0.0, 0.0)  # seed eq. (19)
        g.add("wrist", ca.vertcat(wrist[:, 0] - con.param(P, "start"), wrist[:, -1] - con.param(P, "end")),
              0.0, 0.0)  # seed eq. (18)
        # seed eq. (17), relaxed above the destination height (constraints.elevating)
        g.add("elevating", [local(_elevating_function(), q_prev=Q[:, j - 1], q_next=Q[:, j], P=P)["elevating"]
                            for j in range(1, N_SEQUENCES)], 0.0, np.inf)
        g.add("rom", Q, lambda rt, ctx: rt.rom_lo, lambda rt, ctx: rt.rom_hi)  # seed eq. (13)
        g.add("collision", [o["collision"] for o in outs], con.clearance_lower_bounds(N_SEQUENCES),
              np.inf)  # seed eqs. (20)-(22), and the surfaces
        g.add("floor", [o["box_bottom"] for o in outs], lambda rt, ctx: -rt.body.ankle_height, np.inf)
        # task `balance` "feet": heel ≤ centre of pressure ≤ toe (constraints.centre_of_pressure_rows;
        # not in the seed, whose ankle objective stands for balance); free for "none"
        g.add("cop", [o["cop"] for o in outs], lambda rt, ctx: con.balance_lower_bound(rt), np.inf)
        if tma_constraint:
            g.add("tma", [o["tma"] for o in outs], lambda rt, ctx: rt.body.heel_x, lambda rt, ctx: rt.body.toe_x)
        g.add("technique", con.technique_row(Q[:, 0], P), -np.inf, 0.0)  # task `technique`, at lift-off
        # task `postures.during`: q(t) of the spline at each frame's time, held where observed
        # (problem/observed.py); free for the frames not in use
        s_frames = con.param(P, "frames")
        g.add("frames", [C @ frame_basis_function()(s_frames[k]).T for k in range(s_frames.shape[0])],
              lambda rt, ctx: rt.frame_lo.ravel(), lambda rt, ctx: rt.frame_hi.ravel())
        if capacity:  # the subject's strength on the active torque, k times (problem/capacity.py)
            g.add("strength", [local(_strength_function(False), q=Q[:, j], qd=QD[:, j], tau=TAU[:, j], P=P)["strength"]
                               for j in range(N_SEQUENCES)], lambda rt, ctx: cap.strength_row_lower(rt), np.inf)
        if dense_limits:
            # seed eq. (13) between the sequences: τ_ID(q, q̇, q̈)/s within the scaled limits and q
            # within its range at each check time; τ here is an expression of the control points
            # (no torque variables), so the design vector is unchanged. Also the body–box
            # collision (seed eqs. (20)-(22)), the same smooth margin ≥ 0 as at the sequences.
            rows = tuple(ca.sparsify(ca.DM(spline_basis(self._s_check, k).T)) for k in range(3))
            QC, tau_c, coll_c, cop_c = _limit_checks(local, C, T, P, rows)
            g.add("torque_dense", tau_c, lambda rt, ctx: _scaled_torque_limits(rt)[0],
                  lambda rt, ctx: _scaled_torque_limits(rt)[1])
            g.add("rom_dense", QC, lambda rt, ctx: rt.rom_lo, lambda rt, ctx: rt.rom_hi)
            g.add("collision_dense", coll_c, con.clearance_lower_bounds_at(self._s_check).ravel(), np.inf)
            g.add("cop_dense", cop_c, lambda rt, ctx: con.balance_lower_bound(rt), np.inf)
            if capacity:
                g.add("strength_dense", _strength_checks(local, C, T, P, rows), lambda rt, ctx: cap.strength_row_lower(rt),
                      np.inf)
        if n_slots:
            # a slot sits where a limit was broken; it holds the limit with a small margin so
            # that the neighbouring samples are met too (without it the peak moves by one sample)
            Bs = ca.reshape(S, 15, n_slots)  # column j: basis rows of q, q̇, q̈ at slot j's time
            slot_rows = (Bs[0:5, :], Bs[5:10, :], Bs[10:15, :])
            QS, tau_s, coll_s, cop_s = _limit_checks(local, C, T, P, slot_rows)
            m_tau, m_q, m_coll, m_cop = SLOT_MARGINS
            g.add("torque_slots", tau_s,
                  _slot_bound(lambda rt: _scaled_torque_limits(rt)[0] * (1 - m_tau), -np.inf, 5, n_slots),
                  _slot_bound(lambda rt: _scaled_torque_limits(rt)[1] * (1 - m_tau), np.inf, 5, n_slots))
            g.add("rom_slots", QS, _slot_bound(lambda rt: rt.rom_lo + m_q, -np.inf, 5, n_slots),
                  _slot_bound(lambda rt: rt.rom_hi - m_q, np.inf, 5, n_slots))
            keep = list(self.slot_clearance_rows)
            g.add("collision_slots", [c[keep] for c in coll_s],
                  _slot_clearance_bound(m_coll, n_slots, self.slot_clearance_rows), np.inf)
            g.add("cop_slots", cop_s, _slot_bound(lambda rt: np.full(2, con.balance_lower_bound(rt, m_cop)),
                                                  -np.inf, 2, n_slots), np.inf)
            if capacity:
                g.add("strength_slots", _strength_checks(local, C, T, P, slot_rows),
                      _slot_bound(lambda rt: np.full(cap.N_STRENGTH_ROWS, cap.strength_row_lower(rt) + m_tau),
                                  -np.inf, cap.N_STRENGTH_ROWS, n_slots), np.inf)
        f = sum(local(_cost_function(), q=Q[:, j], qdd=QDD[:, j], tau=TAU[:, j], P=P, s=s_nodes[j])["cost"]
                for j in range(N_SEQUENCES))
        name = "paper" + ("_tma" if tma_constraint else "") + ("_dense" if dense_limits else "") \
            + (f"_slots{n_slots}" if n_slots else "") + ("_retry" if retry else "") + ("_capacity" if capacity else "") \
            + "".join(f"_no_{end}" for end in SURFACE_ENDS if n_slots and end not in surface_ends)
        self.x_blocks = {"control_points": slice(0, 5 * N_CONTROL), "tau": slice(5 * N_CONTROL, x.shape[0])}
        if n_slots:  # re-solves from a converged solution and its multipliers (liftsim.refine)
            options = SLOT_RETRY_OPTIONS if retry else SLOT_WARM_START_OPTIONS
        else:  # the node-only solve from an IK guess has its budget; "dense" and held solves keep Ipopt's
            options = None if dense_limits or capacity else NODE_ONLY_OPTIONS
        self._compile(name, x, P, f, g, extra_p=S if n_slots else None, options=options, t0=t0, local=local)

    def variable_bounds(self, rt):
        lo_t, hi_t = cap.net_torque_bounds(rt)
        lbx = np.r_[np.tile(rt.rom_lo, N_CONTROL), np.tile(lo_t, N_SEQUENCES)]
        ubx = np.r_[np.tile(rt.rom_hi, N_CONTROL), np.tile(hi_t, N_SEQUENCES)]
        # the first and last control points are q(0) and q(T): observed postures bound them
        last = slice(5 * (N_CONTROL - 1), 5 * N_CONTROL)
        (lbx[:5], ubx[:5]), (lbx[last], ubx[last]) = rt.end_bounds("start"), rt.end_bounds("end")
        return lbx, ubx

    def slot_params(self, times_s, P) -> np.ndarray:
        """The 15·n_slots numbers after P for check times `times_s` (s; at most n_slots; unused
        slots repeat t = 0, where their bounds leave them free)."""
        s_norm = np.zeros(self.n_slots)
        s_norm[: len(times_s)] = np.clip(np.asarray(times_s, dtype=float) / _duration(P), 0.0, 1.0)
        return np.hstack([spline_basis(s_norm, k) for k in range(3)]).ravel()  # (n_slots, 15)

    def full_params(self, P, slot_times_s=()):
        return np.r_[P, self.slot_params(slot_times_s, P)] if self.n_slots else P

    def check_times(self, x, P):
        return None if self._s_check is None else self._s_check * _duration(P)

    def initial_guess(self, rt):
        """IK start/end postures, the interior knots by IK of via points around the surfaces
        (transcription.common.via_postures; linear interpolation where no surface is in the
        way), torques from inverse dynamics of that motion; later guesses only if needed."""
        for qs, qe in ik_pairs_lazy(rt, converged_first=True):
            Cn = via_postures(rt, qs, qe, KNOTS)
            x0 = np.r_[Cn.ravel(order="F"), np.zeros(5 * N_SEQUENCES)]
            qn, qdn, qddn = self.dense(x0, rt.P, self.node_times(x0, rt.P))
            x0[5 * N_CONTROL:] = evaluate_task(rt, qn, qdn, qddn)["tau"].ravel()  # ID + grip, node by node
            yield x0

    def node_times(self, x, P):
        return np.linspace(0.0, _duration(P), N_SEQUENCES)

    def node_states(self, x, P):
        x = np.asarray(x).ravel()
        Cn = x[: 5 * N_CONTROL].reshape(5, N_CONTROL, order="F")
        TAUn = x[5 * N_CONTROL:].reshape(5, N_SEQUENCES, order="F")
        return spline_basis(np.linspace(0.0, 1.0, N_SEQUENCES), 0) @ Cn.T, TAUn.T

    def dense(self, x, P, t):
        x = np.asarray(x).ravel()
        Cn = x[: 5 * N_CONTROL].reshape(5, N_CONTROL, order="F")
        T = _duration(P)
        s = np.clip(np.asarray(t, dtype=float) / T, 0.0, 1.0)
        return (spline_basis(s, 0) @ Cn.T, spline_basis(s, 1) @ Cn.T / T, spline_basis(s, 2) @ Cn.T / T**2)


def _duration(P) -> float:
    return float(np.asarray(P)[con.PARAM_INDEX["duration"]][0])
