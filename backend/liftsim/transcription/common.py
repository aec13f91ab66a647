"""Shared pieces of the transcriptions: Ipopt options, progress callback, initial postures."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable, Union

import casadi as ca
import numpy as np

from liftsim.problem import constraints as con
from liftsim.settings import limit_blas_threads

if TYPE_CHECKING:
    from liftsim.transcription.local import LocalCalls

limit_blas_threads()  # before the first nlpsol loads OpenBLAS (liftsim/settings.py)

IPOPT_OPTIONS: dict[str, Any] = {
    "ipopt.print_level": 0,
    "print_time": False,
    "ipopt.linear_solver": "mumps",
    "ipopt.tol": 1e-8,
    "ipopt.constr_viol_tol": 1e-8,
    "ipopt.max_iter": 1000,
    "ipopt.sb": "yes",
    # no multipliers of the parameters (nothing reads lam_p): nlpsol then neither builds nor
    # evaluates its gradient of the Lagrangian in x and p (a build and a post-solve call saved)
    "calc_lam_p": False,
    "no_nlp_grad": True,
    # no MC64 permutation and scaling of the KKT matrix in MUMPS: on the 50 random lifts of
    # tests/solve/test_random_suite.py the same iterations and outcomes, and less CPU (measured:
    # CHANGELOG.md, "Engine speed")
    "ipopt.mumps_permuting_scaling": 0,
}


class ProgressCallback(ca.Callback):
    """Ipopt `iteration_callback`: forwards (iteration, objective, inf_pr) to `self.progress`.

    One instance lives with each compiled solver; `progress`, `lbg`, `ubg` are set per solve."""

    def __init__(self, name: str, ng: int):
        ca.Callback.__init__(self)
        self.ng = ng
        self.progress: Callable[[dict], None] | None = None
        self.lbg = np.zeros(ng)
        self.ubg = np.zeros(ng)
        self.iteration = 0
        self.max_iter: int | None = None  # per solve: stop Ipopt after this many iterations
        self.construct(name, {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        # only f and g are read: the other inputs are given no room, so no copy of x and of the
        # multipliers is made for the callback at every iteration
        n = ca.nlpsol_out(i)
        if n == "f":
            return ca.Sparsity.scalar()
        if n == "g":
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)

    def eval(self, arg):
        if self.progress is not None:
            g = np.asarray(arg[ca.nlpsol_out().index("g")]).ravel()
            viol = np.maximum(self.lbg - g, 0) + np.maximum(g - self.ubg, 0)
            self.progress({"iteration": self.iteration,
                           "objective": float(arg[ca.nlpsol_out().index("f")]),
                           "inf_pr": float(viol.max()) if viol.size else 0.0})
        self.iteration += 1
        return [1 if self.max_iter is not None and self.iteration > self.max_iter else 0]


# A bound of a constraint block: a number or array, or a function of (resolved task, context)
# giving one, evaluated per solve (problem.resolved.ResolvedTask; context: e.g. how many check
# slots are in use).
Bound = Union[float, np.ndarray, Callable[[Any, dict], Any]]


@dataclass
class Block:
    """One named group of constraint rows, declared with its bounds."""

    name: str
    rows: Any  # ca.SX column
    lower: Bound
    upper: Bound


class Constraints:
    """The NLP's constraint vector g as named blocks, each declared once with its bounds, so that
    adding a constraint is one `add` in one place; rows keep the order of the `add` calls."""

    def __init__(self) -> None:
        self.blocks: list[Block] = []

    def add(self, name: str, rows, lower: Bound, upper: Bound) -> None:
        self.blocks.append(Block(name, ca.vec(rows) if not isinstance(rows, list) else ca.vertcat(*rows),
                                 lower, upper))

    def g(self):
        return ca.vertcat(*[b.rows for b in self.blocks])

    def slices(self) -> dict[str, slice]:
        out, k = {}, 0
        for b in self.blocks:
            out[b.name] = slice(k, k + b.rows.shape[0])
            k += b.rows.shape[0]
        return out

    def bounds(self, rt, context: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(lbg, ubg) for a resolved task: every bound broadcast to its block's rows."""
        context = context or {}
        lo, hi = [], []
        for b in self.blocks:
            n = b.rows.shape[0]
            for bound, out in ((b.lower, lo), (b.upper, hi)):
                v = bound(rt, context) if callable(bound) else bound
                v = np.asarray(v, dtype=float).ravel()
                if n % max(v.size, 1):
                    raise ValueError(f"constraint block {b.name}: {v.size} bounds for {n} rows")
                out.append(np.tile(v, n // v.size))  # a per-joint bound repeats over the block's times
        return np.concatenate(lo), np.concatenate(hi)


class Transcription:
    """A compiled transcription: the NLP's solver and everything a solve needs besides the
    numbers. A subclass builds its NLP in `__init__` (keyword arguments only) and answers:
    bounds, initial guesses, the node times and states, and the dense motion at any time."""

    kind: str = ""
    n_nodes: int = 0
    n_slots: int = 0  # check slots whose times are parameters after P (paper, limit_checks "adaptive")

    def _compile(self, name: str, x, P, f, constraints: Constraints, extra_p=None, options: dict | None = None,
                 t0: float = 0.0, local: LocalCalls | None = None) -> None:
        """nlpsol with the progress callback; records sizes, block slices and the build time.
        With `local` (transcription/local.py), f and g hold its calls' outputs and nlpsol is given
        its derivatives."""
        g = constraints.g()
        p = P if extra_p is None else ca.vertcat(P, extra_p)
        if local is not None:
            f, g, derivatives = local.nlp(f, g, p)
            options = dict(options or {}, **derivatives)
        self.constraints = constraints
        self.g_blocks = constraints.slices()
        self.nx, self.ng = x.shape[0], g.shape[0]
        self.callback = ProgressCallback(f"{name}_cb", self.ng)
        opts = dict(IPOPT_OPTIONS, iteration_callback=self.callback, **(options or {}))
        self.solver = ca.nlpsol(name, "ipopt", {"x": x, "p": p, "f": f, "g": g}, opts)
        self.build_time_s = time.perf_counter() - t0

    def variable_bounds(self, rt) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def bounds(self, rt, slot_times_s=()):
        """(lbx, ubx, lbg, ubg) for a resolved task (problem.resolved.ResolvedTask), with check
        slots in use at `slot_times_s` (paper, limit_checks "adaptive")."""
        lbx, ubx = self.variable_bounds(rt)
        lbg, ubg = self.constraints.bounds(rt, {"n_active_slots": len(slot_times_s), "slot_times_s": list(slot_times_s)})
        return lbx, ubx, lbg, ubg

    def initial_guess(self, rt):
        """Deterministic initial guesses for a resolved task, lazily (later ones only if asked)."""
        raise NotImplementedError

    def node_times(self, x, P) -> np.ndarray:
        raise NotImplementedError

    def node_states(self, x, P) -> tuple[np.ndarray, np.ndarray]:
        """q and τ at the nodes, (n_nodes, 5) each."""
        raise NotImplementedError

    def dense(self, x, P, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q̇, q̈ at any times t, from the solution's own continuous representation."""
        raise NotImplementedError

    def check_times(self, x, P) -> np.ndarray | None:
        """Fixed limit-check times between the nodes (paper limit_checks "dense"), or None."""
        return None

    def full_params(self, P: np.ndarray, slot_times_s=()) -> np.ndarray:
        """The solver's parameter vector: P, then the slot parameters (if this has slots)."""
        return P


# ---- deterministic initial guess: inverse kinematics of the start and end postures ----
# Nominal postures (deg) the IK stays close to: a semi-squat reaching forward-down at the start,
# upright with the arms forward at the end; the IK picks the nearest posture (ROM and collision
# constraints on) that puts the wrist on the target.
NOMINAL_START_DEG = np.array([15.0, 60.0, 60.0, 30.0, 20.0])
NOMINAL_END_DEG = np.array([0.0, 5.0, 5.0, 60.0, 60.0])
# fallback guesses, tried in order only if the first solve fails (deterministic multistart)
NOMINAL_PAIRS_DEG = (
    (NOMINAL_START_DEG, NOMINAL_END_DEG),
    (np.array([5.0, 20.0, 100.0, 40.0, 10.0]), np.array([0.0, 0.0, 0.0, 45.0, 80.0])),
    (np.array([20.0, 100.0, 40.0, 40.0, 30.0]), np.array([0.0, 10.0, 10.0, 80.0, 40.0])),
)

_IK: dict[str, Any] = {}


def _ik_solver():
    if "solver" not in _IK:
        q = ca.SX.sym("q", 5)
        P = ca.SX.sym("P", con.N_PARAMS)
        qn = ca.SX.sym("qn", 5)
        g = ca.vertcat(con.wrist_residual(q, P, "start"), con.collision_margins(q, P))
        nlp = {"x": q, "p": ca.vertcat(P, qn), "f": ca.sumsqr(q - qn), "g": g}
        opts = {k: v for k, v in IPOPT_OPTIONS.items()}
        opts["ipopt.tol"] = 1e-10
        _IK["solver"] = ca.nlpsol("ik", "ipopt", nlp, opts)
        _IK["ng"] = g.shape[0]
    return _IK["solver"], _IK["ng"]


def ik_posture(P: np.ndarray, which: str, rom: tuple[np.ndarray, np.ndarray], nominal_deg=None,
               restarts: bool = False) -> np.ndarray:
    """Joint angles (rad) within `rom` (lo, hi) putting the wrist on the `which` target, nearest
    the nominal posture. `restarts`: where Ipopt does not converge from the nominal posture
    (it can stall against a surface's rows from there), the same problem from each fallback
    nominal posture in turn, the first that converges."""
    solver, ng = _ik_solver()
    Pw = np.array(P, dtype=float)
    Pw[con.PARAM_INDEX["start"]] = P[con.PARAM_INDEX[which]]
    if nominal_deg is None:
        nominal_deg = NOMINAL_START_DEG if which == "start" else NOMINAL_END_DEG
    qn = np.radians(nominal_deg)
    lo, hi = rom
    lbg = np.r_[np.zeros(2), con.clearance_lower_bounds(2)[: con.N_CLEARANCES]]  # a resting box: contact
    ubg = np.r_[np.zeros(2), np.full(ng - 2, np.inf)]
    sol = solver(x0=np.clip(qn, lo, hi), p=np.r_[Pw, qn], lbx=lo, ubx=hi, lbg=lbg, ubg=ubg)
    _IK["success"] = bool(solver.stats()["success"])
    first = np.asarray(sol["x"]).ravel()
    for x0 in [np.radians(q) for pair in NOMINAL_PAIRS_DEG[1:] for q in pair] if restarts else ():
        if _IK["success"]:
            break
        sol = solver(x0=np.clip(x0, lo, hi), p=np.r_[Pw, qn], lbx=lo, ubx=hi, lbg=lbg, ubg=ubg)
        _IK["success"] = bool(solver.stats()["success"])
    return np.asarray(sol["x"]).ravel() if _IK["success"] else first


def ik_at(P: np.ndarray, wrist_xy, rom, nominal_deg) -> np.ndarray | None:
    """`ik_posture` for any wrist point; None where the IK does not converge."""
    Pw = np.array(P, dtype=float)
    Pw[con.PARAM_INDEX["start"]] = wrist_xy
    q = ik_posture(Pw, "start", rom, nominal_deg)
    return q if _IK["success"] else None


VIA_MARGIN_M = 0.03  # how far the guessed box path clears a surface's edge and top


def via_postures(rt, qs: np.ndarray, qe: np.ndarray, s_knots: np.ndarray) -> np.ndarray:
    """(5, len(s_knots)) postures at normalised times `s_knots` (first = qs, last = qe) for an
    initial guess: linear interpolation, except that where the end surface is in the way
    (problem/surfaces.py) the interior postures put the box on a path out behind its edge, up
    above its top and over onto it (by IK, near the interpolated posture). A guess only: the
    solve decides the path."""
    lin = qs[:, None] + (qe - qs)[:, None] * np.asarray(s_knots)[None, :]
    edge, top, bottom = np.asarray(rt.P)[con.PARAM_INDEX["surfaces"]][3:6]
    task = rt.task
    d, h, g = task.box.depth, task.box.height, np.array([task.grip.x, task.grip.y])
    c0, c1 = np.array([task.start.x, task.start.y]) + g, np.array([task.end.x, task.end.y]) + g
    if edge > 5.0 or c0[0] + d / 2 <= edge:  # no end surface, or the path does not meet it
        return lin
    x_behind = min(c0[0], edge - d / 2 - VIA_MARGIN_M)
    above = top + h / 2 + VIA_MARGIN_M
    starts_under = c0[1] + h / 2 <= bottom
    out = lin.copy()
    for k in range(1, len(s_knots) - 1):
        s = s_knots[k]
        if s <= 0.3:  # out behind the edge (still under a shelf, or rising beside a bench)
            c = (x_behind, c0[1] + (0.05 if starts_under else 0.4) * (above - c0[1]))
        elif s <= 0.6:
            c = (x_behind, above)
        else:
            c = (c1[0], max(c1[1], above - VIA_MARGIN_M / 2))
        q = ik_at(rt.P, np.asarray(c) - g, (rt.rom_lo, rt.rom_hi), np.degrees(lin[:, k]))
        if q is not None:
            out[:, k] = q
    return out


def ik_pairs_lazy(rt, converged_first: bool = False):
    """(q_start, q_end) for each nominal pair in NOMINAL_PAIRS_DEG, lazily (fallback postures
    computed only when asked for); the IK keeps observed postures' joints at their given angles
    (their bounds, rt.end_bounds). `converged_first`: a pair whose start or end IK did not
    converge (a posture Ipopt stopped at, not one on the target) comes after the pairs whose
    IK did, in their order, its IK restarted from the other nominal postures (`ik_posture`
    restarts); the order depends on the task alone."""
    later = []
    for a, b in NOMINAL_PAIRS_DEG:
        qs = ik_posture(rt.P, "start", rt.end_bounds("start"), a)
        ok_s = _IK["success"]
        qe = ik_posture(rt.P, "end", rt.end_bounds("end"), b)
        ok_e = _IK["success"]
        if converged_first and not (ok_s and ok_e):
            later.append((a, b, qs if ok_s else None, qe if ok_e else None))
            continue
        yield qs, qe
    for a, b, qs, qe in later:  # only the end whose IK did not converge is solved again, with restarts
        yield (qs if qs is not None else ik_posture(rt.P, "start", rt.end_bounds("start"), a, restarts=True),
               qe if qe is not None else ik_posture(rt.P, "end", rt.end_bounds("end"), b, restarts=True))
