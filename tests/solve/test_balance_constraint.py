"""Task `balance` "feet": the centre of pressure of body and box held between heel and toe
(problem/constraints.py centre_of_pressure_rows), checked against independent references:
- the ground reaction the rows use (constraints.reaction_of, exact derivatives of the system's
  momentum) against central finite differences of the segment and box COM positions;
- held still, the analytic CoP is the COM x of body and box (statics);
- on a solved lift, the rows' CoP against analysis.balance.centre_of_pressure, which works
  from the result JSON alone (second differences in time of the sampled COMs);
- the floor-to-bench lift of tests/solve/test_human_posture.py, whose centre of pressure
  leaves the feet without the constraint, keeps it on them with it.
"""

import casadi as ca
import numpy as np
import pytest

from liftsim.analysis.balance import centre_of_pressure
from liftsim.problem import constraints as con
from liftsim.problem.resolved import resolve
from liftsim.problem.task import SEED_TASK, parse_task
from liftsim.result import cop_excess_m, cop_x, evaluate, evaluate_task
from liftsim.solve import solve_task

from test_human_posture import FLOOR_TO_BENCH


def _motion(t):
    """A smooth test motion (rad) with nonzero velocities and accelerations at every joint."""
    base = np.radians([5.0, 40.0, 80.0, 60.0, 30.0])
    amp = np.radians([8.0, 30.0, 40.0, 35.0, 25.0])
    w = np.array([1.3, 2.1, 1.7, 2.9, 3.3])
    q = base + amp * np.sin(np.outer(t, w))
    qd = amp * w * np.cos(np.outer(t, w))
    qdd = -amp * w**2 * np.sin(np.outer(t, w))
    return q, qd, qdd


def test_ground_reaction_is_the_momentum_rate_plus_the_weight_by_finite_differences():
    rt = resolve(FLOOR_TO_BENCH)
    t = np.linspace(0.1, 1.4, 14)
    dt = 1e-4
    q, qd, qdd = _motion(t)
    ev = evaluate_task(rt, q, qd, qdd)
    masses = np.array([b["mass"] for b in _bodies(rt)])
    m_box, grip = rt.task.box.mass, np.array([rt.task.grip.x, rt.task.grip.y])

    def momentum_arm(tt):  # Σ m_i c_i(q(t)) of body and box, (n, 2)
        e = evaluate_task(rt, *_motion(tt))
        return np.einsum("i,dik->kd", masses, e["coms"]) + m_box * (e["points"][:, 5, :].T + grip)

    acc = (momentum_arm(t + dt) - 2 * momentum_arm(t) + momentum_arm(t - dt)) / dt**2
    M = masses.sum() + m_box
    expected = acc + np.array([0.0, M * rt.body.gravity])
    np.testing.assert_allclose(ev["reaction"], expected, rtol=1e-4, atol=1e-2)


def _bodies(rt):
    from liftsim.model.blocks import model_block
    return model_block(rt.body, rt.task.box.mass, (rt.task.grip.x, rt.task.grip.y))["bodies"]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_still_the_centre_of_pressure_is_the_com_of_body_and_box(seed):
    rt = resolve(FLOOR_TO_BENCH)
    rng = np.random.default_rng(seed)
    q = rng.uniform(rt.rom_lo, rt.rom_hi, size=(6, 5))
    ev = evaluate_task(rt, q, 0 * q, 0 * q)
    masses = np.array([b["mass"] for b in _bodies(rt)])
    m_box = rt.task.box.mass
    com_x = (masses @ ev["coms"][0] + m_box * (ev["points"][0, 5, :] + rt.task.grip.x)) / (masses.sum() + m_box)
    np.testing.assert_allclose(cop_x(ev, rt.body.ankle_height), com_x, atol=1e-9)


def test_the_rows_are_the_centre_of_pressure_inside_heel_and_toe():
    """The NLP's two rows, evaluated numerically, are (x_p − heel')·R_y/(M g) and
    (toe' − x_p)·R_y/(M g), with heel' and toe' BALANCE_MARGIN_M inside the foot."""
    rt = resolve(FLOOR_TO_BENCH)
    q, qd, qdd = _motion(np.array([0.3, 0.9]))
    ev = evaluate_task(rt, q, qd, qdd)
    xs, P = ca.SX.sym("x", 16), ca.SX.sym("P", con.N_PARAMS)
    rows = ca.Function("rows", [xs, P], [con.centre_of_pressure_rows(xs[0:5], xs[5:10], xs[10:15], xs[15], P)])
    W = (sum(b["mass"] for b in _bodies(rt)) + rt.task.box.mass) * rt.body.gravity
    for k in range(2):
        got = np.asarray(rows(np.r_[q[k], qd[k], qdd[k], ev["tau"][k, 0]], rt.P)).ravel()
        xp, Ry = cop_x(ev, rt.body.ankle_height)[k], ev["reaction"][k, 1]
        heel, toe = rt.body.heel_x + con.BALANCE_MARGIN_M, rt.body.toe_x - con.BALANCE_MARGIN_M
        np.testing.assert_allclose(got, [(xp - heel) * Ry / W, (toe - xp) * Ry / W], atol=1e-12)


def test_balance_defaults_to_the_feet_and_the_seed_preset_leaves_it_free():
    assert parse_task(SEED_TASK).balance == "feet"
    assert parse_task({**SEED_TASK, "preset": "seed"}).balance == "none"
    assert parse_task({**SEED_TASK, "preset": "seed", "balance": "feet"}).balance == "feet"
    rt = resolve({**SEED_TASK, "preset": "seed"})
    assert con.balance_lower_bound(rt) == -np.inf
    assert cop_excess_m(np.array([-1.0, 1.0]), rt).max() == 0.0


@pytest.fixture(scope="module")
def floor_to_bench():
    return {b: solve_task({**FLOOR_TO_BENCH, "balance": b}) for b in ("feet", "none")}


@pytest.mark.slow
def test_floor_to_bench_keeps_the_centre_of_pressure_on_the_feet(floor_to_bench):
    held, free = (floor_to_bench[b]["analysis"]["balance"] for b in ("feet", "none"))
    assert not free["cop_inside_throughout"], "without the constraint this lift leaves the feet (its reason to exist)"
    assert held["cop_inside_throughout"], held["cop_verdict"]
    # held 1 cm inside on every check sample (1 mm of tolerance between them), as the analysis reads it
    assert held["min_cop_margin_m"] >= con.BALANCE_MARGIN_M - 2e-3, held["cop_verdict"]
    assert floor_to_bench["feet"]["solver"]["constraint_violations"]["centre_of_pressure_m"] <= 1e-6


@pytest.mark.slow
def test_the_rows_centre_of_pressure_is_the_analysis_one(floor_to_bench):
    """The analysis' CoP (finite differences of the result's sampled COMs) and the rows' (exact
    derivatives) agree on the solved lift, away from the first and last samples."""
    r = floor_to_bench["feet"]
    rt = resolve(r["task"])
    tr = r["trajectory"]
    t = np.asarray(tr["t"])
    q = np.radians(np.column_stack([tr["joint_angles_deg"][j] for j in con.JOINTS]))
    qd = np.radians(np.column_stack([tr["joint_velocities_deg_s"][j] for j in con.JOINTS]))
    qdd = np.radians(np.column_stack([tr["joint_accelerations_deg_s2"][j] for j in con.JOINTS]))
    exact = cop_x(evaluate(q, qd, qdd, rt.p_body, rt.task.box.mass, (rt.task.grip.x, rt.task.grip.y)),
                  rt.body.ankle_height)
    fd = centre_of_pressure(r)["cop_x_m"]
    inner = slice(2, len(t) - 2)
    assert np.max(np.abs(exact[inner] - fd[inner])) < 2e-3


@pytest.mark.slow
def test_collocation_holds_the_centre_of_pressure_at_its_nodes():
    r = solve_task({**FLOOR_TO_BENCH, "transcription": {"kind": "collocation", "n_nodes": 40}})
    assert r["solver"]["success"]
    assert r["solver"]["constraint_violations"]["centre_of_pressure_m"] <= 1e-6
    assert r["analysis"]["balance"]["cop_inside_throughout"], r["analysis"]["balance"]["cop_verdict"]


def test_a_centre_of_pressure_left_outside_is_described_in_words():
    from liftsim.refine import describe
    body = resolve(FLOOR_TO_BENCH).body
    quiet = {"torque_over_limit_frac": 0.0, "range_over_limit_deg": 0.0, "penetration_m": 0.0}
    beyond = describe({**quiet, "cop_outside_m": 0.044, "cop_x_m": body.toe_x + 0.034, "cop_t_s": 1.2}, body)
    assert beyond == ("the centre of pressure is 3.4 cm beyond the toe at t = 1.20 s "
                      "(balance holds it 1 cm inside heel and toe)")
    inside = describe({**quiet, "cop_outside_m": 0.002, "cop_x_m": body.heel_x + 0.008, "cop_t_s": 0.0}, body)
    assert "only 0.8 cm inside the heel at t = 0.00 s" in inside
    assert describe({**quiet, "cop_outside_m": 0.0, "cop_x_m": 0.0, "cop_t_s": 0.0}, body) == ""


@pytest.mark.slow
def test_a_lift_off_balance_on_the_paper_grid_is_found_on_the_collocation_grid():
    """16 kg placed 70 cm out in 1.2 s by the 1.60 m, 55 kg worker: with the centre of pressure
    free the motion leaves the feet; held, the paper transcription finds no motion, and the
    retries before "not_found" (liftsim.continuation) find one on the collocation grid whose
    centre of pressure stays on the feet (held 1 cm inside at the nodes; between them within 2 mm
    of heel and toe on the dense samples)."""
    task = {**FLOOR_TO_BENCH, "box": {**FLOOR_TO_BENCH["box"], "mass": 16.0},
            "end": {**FLOOR_TO_BENCH["end"], "x": 0.70}, "duration": 1.2}
    free = solve_task({**task, "balance": "none"})
    assert not free["analysis"]["balance"]["cop_inside_throughout"]
    assert free["analysis"]["balance"]["min_cop_margin_m"] < -0.02
    held = solve_task(task)
    assert held["solver"]["outcome"] == "solved" and held["solver"]["success"]
    assert held["task"]["transcription"]["kind"] == "collocation"
    assert held["analysis"]["balance"]["min_cop_margin_m"] > -0.002


@pytest.mark.slow
def test_the_collocation_fallback_starts_from_the_paper_transcriptions_nearest_motion():
    """The same lift: none of the paper transcription's own guesses converges, and before any
    neighbour the grid starts from where the first of them stopped (liftsim.continuation
    `nearest`): it converges in fewer iterations than the same grid from its own IK guesses, to a
    motion that holds the grid's limits and keeps the feet's balance."""
    task = {**FLOOR_TO_BENCH, "box": {**FLOOR_TO_BENCH["box"], "mass": 16.0},
            "end": {**FLOOR_TO_BENCH["end"], "x": 0.70}, "duration": 1.2}
    held = solve_task(task)
    s = held["solver"]
    assert s["outcome"] == "solved" and s["initial_guess"] == "warm:x_opt"
    assert "nearest motion" in s["transcription_fallback"]["note"]
    assert s["continuation"] is None and not any(a["success"] for a in s["paper_attempts"])
    grid = {**task, "transcription": held["task"]["transcription"]}
    cold = solve_task(grid, try_harder=False)["solver"]
    assert cold["initial_guess"] == "ik"
    assert s["iterations"] < cold["iterations"], (s["iterations"], cold["iterations"])
    assert held["analysis"]["balance"]["min_cop_margin_m"] > -0.002
    assert s["min_dense_clearance_m"] > -0.005
    # the box comes down onto the bench from above: the relaxed eq. (17), held, not reported broken
    assert s["constraint_violations"]["elevating_m"] < 1e-6, s["constraint_violations"]
    for g in s["transcription_fallback"]["grids_tried"]:  # a coarser grid not taken, and why
        assert g["n_nodes"] < grid["transcription"]["n_nodes"] and g["iterations"] > 0, g
    from liftsim.cli.solve import summary  # `liftsim solve` says so, with the paper's attempts

    line = next(ln for ln in summary(held).splitlines() if ln.startswith("fallback"))
    assert "nearest motion" in line and f"{s['paper_iterations']} iterations" in line, line


@pytest.mark.slow
def test_a_continuation_ends_at_a_warm_start_that_holds_its_limits_only_at_the_sequences():
    """The same lift, its continuation on its own: the first neighbour's warm start converges at
    the time sequences but cannot hold its limits between them, and the continuation stops there
    (the next neighbours' warm starts came back to the same point); that point is then the
    nearest motion."""
    from liftsim import solve as engine
    from liftsim.continuation import continue_from_neighbours, nearest
    from liftsim.problem.structure import structure_key

    task = parse_task({**FLOOR_TO_BENCH, "box": {**FLOOR_TO_BENCH["box"], "mass": 16.0},
                       "end": {**FLOOR_TO_BENCH["end"], "x": 0.70}, "duration": 1.2})
    rt, key = resolve(task), structure_key(task)
    built, slots = engine.get_solver(key)[0], engine.slot_solver_of(key)
    own = engine.solve_guesses(built, rt, slot_solver=slots)
    assert not own["best"]["success"] and not any(n["at_nodes"] for n in own["near"])
    run, record = continue_from_neighbours(own, built, rt, None, slots)
    assert record["from"] is None and len(record["tried"]) == 1, record
    assert record["tried"][0]["neighbour_success"] and record["tried"][0]["limits_not_held_between"]
    x = nearest(run)
    assert any(n["at_nodes"] and n["x"] is x for n in run["near"])
