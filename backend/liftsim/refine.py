"""limit_checks "adaptive": hold the limits on every sample of the trajectory, not only at nodes.

The seed enforces torque limits, ranges of motion and the body–box collision at its 10 time
sequences (seed §3.2); between them the spline is free to break them. Imposing them at many
fixed check times (limit_checks "dense") holds them but makes every solve pay for all the checks.
Here the limits are imposed where they are broken, by constraint generation (as in
semi-infinite programming; Hettich & Kortanek 1993, SIAM Review 35:380, "exchange methods"):

1. solve with the limits at the time sequences (the seed's NLP);
2. evaluate torque (inverse dynamics), joint angles and the exact collision margin on
   CHECK_SAMPLES uniform samples (a superset of the result's trajectory samples);
3. if a sample breaks a limit, add the local maxima of the violation as check times and
   re-solve from the previous solution, with those times as constraint slots of a second
   compiled solver (their times are parameters, so no rebuild); repeat up to MAX_ROUNDS.

Usually no round is needed, sometimes one. What was done is reported in `solver.refinement`.
"""

from __future__ import annotations

import numpy as np

from liftsim.analysis.balance import place_words
from liftsim.model.body import JOINTS
from liftsim.problem import capacity as cap
from liftsim.problem import constraints as con
from liftsim.result import N_SAMPLES, cop_excess_m, cop_x, evaluate_task

CHECK_SAMPLES = 2 * (N_SAMPLES - 1) + 1  # every result sample and the midpoints between them
MAX_ROUNDS = 10  # exchanging slots (EXCHANGE below) takes rounds of its own
# check-slot solvers: the smallest that holds the times found is used (an unused slot's rows still
# cost every Ipopt iteration; docs/engine.md, "Limits between the time sequences")
SLOT_SIZES = (2, 4, 6, 8, 10, 12, 16)
# capacity "held" (problem/capacity.py) checks the strength between the sequences too, so its
# limits need more slots; its solvers are built on first use, not by `prepare`
CAPACITY_SLOT_SIZES = SLOT_SIZES + (24,)
TOL_TORQUE_FRAC = 1e-6  # of the joint's torque scale
TOL_ROM_RAD = 1e-7
TOL_COLLISION_M = 1e-5
# a box that lifts off from (or settles onto) its surface touches it: a clearance of −1 mm there
# is contact, within the smoothing of the NLP's surface rows (constraints.CONTACT_TOL_M)
TOL_SURFACE_M = 1e-3
# task `balance` "feet": the centre of pressure may enter the margin inside heel and toe
# (constraints.BALANCE_MARGIN_M) by at most this much between the sequences
TOL_COP_M = 1e-3
_COLLISION_SCORE_M = 0.01  # 1 cm of penetration ranks with 1 % of a torque scale (selection only)
# The exchange method's drop step: when every slot is in use and a limit is still broken, the
# check times at which no limit is near active (within NEAR of it: a fraction of the joint's
# torque scale, an angle, a clearance, a centre-of-pressure distance) are freed for new ones.
# Without it (EXCHANGE False, the rounds before) such a lift fails with limits not held.
NEAR = (0.02, np.radians(1.0), 0.003, 0.002)
EXCHANGE = True
# a round still going after this many iterations is stopped and solved again from the same start
# by the retry solver (transcription/paper.py, SLOT_RETRY_OPTIONS); when it was set, the few rounds
# past it on the floor-to-bench variants and the random-suite lifts reached the same motion
# retried, in less time (CHANGELOG.md, "The collocation fallback from the paper's nearest
# motion"); since the rounds accept a trial point after one backtrack none of those rounds reaches
# it, and it stays as the guard it was for the lifts that do
ROUND_MAX_ITER = 100
# and the retry stops after this many: the retried rounds of those lifts that converged took fewer;
# the ones that did not ran to Ipopt's max_iter and failed
ROUND_RETRY_MAX_ITER = 300


def sample_violations(built, x, rt) -> dict:
    """Violations on the check samples of resolved task `rt`: per sample the worst torque excess
    (fraction of the joint's torque scale), range excess (rad), penetration (m) and, for task
    `balance` "feet", centre-of-pressure excess (m), and where the worst are."""
    t = np.linspace(0.0, rt.task.duration, CHECK_SAMPLES)
    q, qd, qdd = built.dense(x, rt.P, t)
    ev = evaluate_task(rt, q, qd, qdd)
    (lo_t, hi_t), lo_q, hi_q, scale = cap.net_torque_bounds(rt), rt.rom_lo, rt.rom_hi, rt.torque_scale
    tau_excess = np.maximum((ev["tau"] - hi_t) / scale, (lo_t - ev["tau"]) / scale)  # (n, 5)
    if rt.strength_held:  # the subject's strength on the active torque (problem/capacity.py), per joint
        rows = -cap.strength_rows_batch(q, qd, ev["tau"], rt.P)  # > 0: over k times the strength
        for i, j in enumerate(cap.STRENGTH_JOINTS):
            tau_excess[:, j] = np.maximum(rows[:, 2 * i], rows[:, 2 * i + 1])
    rom_excess = np.maximum(q - hi_q, lo_q - q)
    margins = con.collision_margins_exact_batch(ev["points"], ev["phi"], rt.P)
    # the box rests on its surfaces at t = 0 and t = T (contact, not penetration): the NLP's own
    # rows hold those two instants (constraints.clearance_lower_bounds)
    nb = len(con.COLLISION_SEGMENTS)
    margins[[0, -1], nb:] = np.maximum(margins[[0, -1], nb:], 0.0)
    margins[:, nb:] = np.where(margins[:, nb:] > -TOL_SURFACE_M, np.maximum(margins[:, nb:], 0.0), margins[:, nb:])
    pen = -margins.min(axis=1)
    cop = cop_x(ev, rt.body.ankle_height)
    cop_out = cop_excess_m(cop, rt)
    score = np.maximum.reduce([np.where(tau_excess.max(1) > TOL_TORQUE_FRAC, tau_excess.max(1), 0.0),
                               np.where(rom_excess.max(1) > TOL_ROM_RAD, rom_excess.max(1), 0.0),
                               np.where(pen > TOL_COLLISION_M, pen / _COLLISION_SCORE_M, 0.0),
                               np.where(cop_out > TOL_COP_M, cop_out / _COLLISION_SCORE_M, 0.0)])
    # how close each sample comes to its nearest limit, in units of NEAR (> 0: near active)
    n_tau, n_q, n_c, n_p = NEAR
    cop_signed = (np.maximum(rt.body.heel_x + con.BALANCE_MARGIN_M - cop, cop - rt.body.toe_x + con.BALANCE_MARGIN_M)
                  if rt.task.balance == "feet" else np.full_like(cop, -np.inf))
    near = np.maximum.reduce([1.0 + tau_excess.max(1) / n_tau, 1.0 + rom_excess.max(1) / n_q,
                              1.0 + pen / n_c, 1.0 + cop_signed / n_p])
    k_t, j_t = np.unravel_index(int(np.argmax(tau_excess)), tau_excess.shape)
    k_q, j_q = np.unravel_index(int(np.argmax(rom_excess)), rom_excess.shape)
    k_c = int(np.argmax(pen))
    k_p = int(np.argmax(cop_out))
    worst = {"torque_over_limit_frac": float(max(0.0, tau_excess[k_t, j_t])), "torque_joint": JOINTS[j_t],
             "torque_t_s": float(t[k_t]), "strength_held": rt.strength_held,
             "range_over_limit_deg": float(np.degrees(max(0.0, rom_excess[k_q, j_q]))),
             "range_joint": JOINTS[j_q], "range_t_s": float(t[k_q]),
             "penetration_m": float(max(0.0, pen[k_c])),
             "penetration_segment": con.CLEARANCES[int(np.argmin(margins[k_c]))],
             "penetration_t_s": float(t[k_c]),
             "cop_outside_m": float(cop_out[k_p]), "cop_x_m": float(cop[k_p]), "cop_t_s": float(t[k_p])}
    return {"t": t, "score": score, "near": np.maximum(near, 0.0), "worst": worst}


def new_check_times(viol: dict, have: list[float], room: int) -> list[float]:
    """Up to `room` sample times not already among `have`: where the violation peaks (local
    maxima, worst first), then the first and last sample of each violated stretch, so that a
    stretch (the box's corner passing a surface's edge, say) is held at both ends at once rather
    than one instant per round."""
    s, t = viol["score"], viol["t"]
    peaks = [k for k in np.flatnonzero(s > 0)
             if s[k] >= s[max(k - 1, 0)] and s[k] >= s[min(k + 1, len(s) - 1)]]
    peaks.sort(key=lambda k: -s[k])
    bad = s > 0
    edges = [k for k in np.flatnonzero(bad) if not bad[max(k - 1, 0)] or not bad[min(k + 1, len(s) - 1)]
             or k in (0, len(s) - 1)]
    out: list[float] = []
    for k in peaks + sorted(edges, key=lambda k: -s[k]):
        if len(out) >= room:
            break
        if all(abs(t[k] - h) > 1e-9 for h in have + out):
            out.append(float(t[k]))
    return out


def still_near(viol: dict, times: list[float]) -> list[float]:
    """The check times at which a limit is still near active or broken (the others are slack)."""
    t = viol["t"]
    keep = []
    for h in times:
        k = int(np.argmin(np.abs(t - h)))
        if viol["near"][k] > 0 or viol["score"][k] > 0:
            keep.append(h)
    return keep


def describe(worst: dict, body) -> str:
    """The worst remaining violation in words: the joint or segment, by how much, when."""
    parts = []
    if worst["torque_over_limit_frac"] > TOL_TORQUE_FRAC:
        j = worst["torque_joint"]
        lo, hi = body.joint_torque_limits_Nm[j]
        frac = worst["torque_over_limit_frac"] * max(abs(lo), abs(hi))
        limit = "its strength" if j in ("ankle", "knee", "hip") and worst.get("strength_held") else "its limit"
        parts.append(f"{j} torque exceeds {limit} by {frac:.1f} N·m at t = {worst['torque_t_s']:.2f} s")
    if worst["range_over_limit_deg"] > np.degrees(TOL_ROM_RAD):
        parts.append(f"{worst['range_joint']} angle leaves its range by {worst['range_over_limit_deg']:.2f}° "
                     f"at t = {worst['range_t_s']:.2f} s")
    if worst["penetration_m"] > TOL_COLLISION_M:
        what = worst["penetration_segment"]
        what = f"the box enters the {what}" if what in con.COLLISION_SEGMENTS else f"the {what} is breached"
        parts.append(f"{what} by {1000 * worst['penetration_m']:.1f} mm at t = {worst['penetration_t_s']:.2f} s")
    if worst.get("cop_outside_m", 0.0) > TOL_COP_M:
        x = worst["cop_x_m"]
        only = "only " if body.heel_x <= x <= body.toe_x else ""
        parts.append(f"the centre of pressure is {only}{place_words(x, body.heel_x, body.toe_x)} at "
                     f"t = {worst['cop_t_s']:.2f} s (balance holds it "
                     f"{100 * con.BALANCE_MARGIN_M:.0f} cm inside heel and toe)")
    return "; ".join(parts)


def _warm(sol, built) -> dict:
    """Multipliers of the previous solve for a warm start: the node-only NLP's rows come first in
    every slot solver; the slot rows start at zero."""
    n_base = built.g_blocks["torque_slots"].start
    lam_g = np.zeros(built.ng)
    lam_g[:n_base] = np.asarray(sol["lam_g"]).ravel()[:n_base]
    return {"lam_x0": np.asarray(sol["lam_x"]).ravel(), "lam_g0": lam_g}


def rounds_done(rounds: list[dict]) -> int:
    """How many limit-check rounds a report's `rounds` ran: a round stopped at ROUND_MAX_ITER and
    solved again (its first entry marked `retried`) is one round, not two."""
    return sum(not r.get("retried") for r in rounds)


def hold_everywhere(run, built, slot_solver, sol, rt, progress=None, sizes=SLOT_SIZES, retry: bool = True):
    """Constraint generation from a solution `sol` of the node-only NLP `built` (same design
    vector and spline as the slot solvers). `slot_solver(n)` gives a compiled slot solver with at
    least n slots (one of SLOT_SIZES), built when first asked for; `run(built, x0, p, bounds,
    progress, **warm)` solves once (liftsim.solve._run). Returns (x, report, ok): the final design
    vector, what was done (with the objective at that vector), and whether every check sample meets
    every limit. `retry` (without a budget of its own for every solve, liftsim.solve solve_guesses
    `max_iter`): a round past ROUND_MAX_ITER iterations is solved again by `slot_solver(n, retry=True)`."""
    x, f = np.asarray(sol["x"]).ravel(), float(sol["f"])
    viol = sample_violations(built, x, rt)
    times: list[float] = []
    rounds = []
    while viol["score"].max() > 0 and rounds_done(rounds) < MAX_ROUNDS:
        added = new_check_times(viol, times, sizes[-1] - len(times))
        if not added and EXCHANGE:  # the slots are full: free the slack ones, then try again
            kept = still_near(viol, times)
            if len(kept) < len(times):
                times = kept
                added = new_check_times(viol, times, sizes[-1] - len(times))
        if not added:
            break
        times = times + added
        built = slot_solver(next(n for n in sizes if n >= len(times)))
        bounds = built.bounds(rt, slot_times_s=times)
        warm = _warm(sol, built)
        sol_r, stats, dt = run(built, x, built.full_params(rt.P, times), bounds, progress,
                               **({"max_iter": ROUND_MAX_ITER} if retry else {}), **warm)
        if retry and stats["return_status"] == "User_Requested_Stop":  # again, with the larger barrier
            rounds.append({"check_times_s": list(times), "iterations": int(stats["iter_count"]),
                           "status": stats["return_status"], "success": False, "solve_time_s": dt,
                           "retried": True})
            built = slot_solver(built.n_slots, retry=True)
            sol_r, stats, dt = run(built, x, built.full_params(rt.P, times), bounds, progress,
                                   max_iter=ROUND_RETRY_MAX_ITER, **warm)
        sol = sol_r
        rounds.append({"check_times_s": list(times), "iterations": int(stats["iter_count"]),
                       "status": stats["return_status"], "success": bool(stats["success"]),
                       "solve_time_s": dt})
        if not stats["success"]:
            break
        x, f = np.asarray(sol["x"]).ravel(), float(sol["f"])
        viol = sample_violations(built, x, rt)
    ok = bool(viol["score"].max() == 0) and all(r["success"] for r in rounds if not r.get("retried"))
    report = {"check_samples": CHECK_SAMPLES, "rounds": rounds, "check_times_s": times,
              "max_slots": sizes[-1], "holds_everywhere": ok, "worst_remaining": viol["worst"],
              "objective": f}
    return x, report, ok
