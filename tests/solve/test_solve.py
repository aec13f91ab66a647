"""The seed task end to end, in the default preset and the seed preset: success, and every
constraint re-checked independently of the solver."""

import copy
import json

import numpy as np
import pytest
from _constraint_check import check_result_constraints

from liftsim.model.body import JOINTS, SEED_BODY, body_param_vector
from liftsim.model.newton_euler import inverse_dynamics_ne
from liftsim.problem.errors import TaskUnreachable
from liftsim.problem.structure import structure_key
from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK, task_body
from liftsim.solve import solve_task

P = body_param_vector(SEED_BODY)


@pytest.fixture(scope="module")
def seed_result():
    return solve_task(SEED_TASK)


@pytest.fixture(scope="module", params=["default", "seed"])
def case(request, seed_result):
    """(task, body, result) of the seed lift in each preset."""
    if request.param == "default":
        return SEED_TASK, task_body(SEED_TASK), seed_result
    return SEED_PRESET_TASK, task_body(SEED_PRESET_TASK), solve_task(SEED_PRESET_TASK)


def _fk(q_deg, body):
    """Independent numpy forward kinematics of docs/contract.md, Conventions (rows = samples)."""
    q = np.radians(q_deg)
    L = {s.name: s.length for s in body.segments}
    ph = np.pi / 2 - q[:, 0]
    pts = [np.zeros((len(q), 2))]
    for name, dq, sign in (("shank", None, 0), ("thigh", 1, 1), ("trunk", 2, -1)):
        if dq is not None:
            ph = ph + sign * q[:, dq]
        pts.append(pts[-1] + L[name] * np.c_[np.cos(ph), np.sin(ph)])
    ph_tr = ph
    ph = ph_tr - np.pi + q[:, 3]
    pts.append(pts[-1] + L["upper_arm"] * np.c_[np.cos(ph), np.sin(ph)])
    ph = ph + q[:, 4]
    pts.append(pts[-1] + L["forearm"] * np.c_[np.cos(ph), np.sin(ph)])
    return np.stack(pts, axis=1)  # (n, 6, 2)


def _nodes(res, key):
    return np.column_stack([res["nodes"][key][j] for j in JOINTS])


def test_seed_task_solves_and_meets_every_constraint(case):
    task, body, r = case
    s = r["solver"]
    assert s["success"] and s["n_variables"] == 75
    q_n = _nodes(r, "joint_angles_deg")
    tau_n = _nodes(r, "joint_torques_Nm")
    pts_n = _fk(q_n, body)
    # seed eq. (18): wrist at the start and end targets (from the dense trajectory too)
    wr = np.asarray(r["trajectory"]["points"]["wrist"])
    for pt, (x, y) in ((wr[0], task["start"].values()), (wr[-1], task["end"].values())):
        assert np.hypot(pt[0] - x, pt[1] - y) < 1e-4
    np.testing.assert_allclose(pts_n[[0, -1], 5], [[0.49, 0.365], [0.46, 1.37]], atol=1e-4)
    # seed eq. (17): elevating, at the time sequences (relaxed above the destination height)
    y = pts_n[:, 5, 1]
    assert (y[1:] - np.minimum(y[:-1], task["end"]["y"])).min() >= -1e-7 - 5e-4
    # seed eq. (13): ranges of motion and torque limits at the time sequences
    for i, j in enumerate(JOINTS):
        lo, hi = body.joint_ranges_deg[j]
        assert lo - 1e-5 <= q_n[:, i].min() and q_n[:, i].max() <= hi + 1e-5, j
        lo, hi = body.joint_torque_limits_Nm[j]
        assert lo - 1e-4 <= tau_n[:, i].min() and tau_n[:, i].max() <= hi + 1e-4, j
    # seed eqs. (20)-(22): no body point of shank, thigh, trunk inside the box rectangle
    d, h = task["box"]["depth"], task["box"]["height"]
    grip = np.array([r["model"]["box_grip_m"]["x"], r["model"]["box_grip_m"]["y"]])
    for k in range(len(q_n)):
        w = pts_n[k, 5] + grip
        for a, b in ((0, 1), (1, 2), (2, 3)):
            for f in np.linspace(0.25, 1.0, 4):
                p = pts_n[k, a] + f * (pts_n[k, b] - pts_n[k, a])
                inside = (w[0] - d / 2 + 1e-6 < p[0] < w[0] + d / 2 - 1e-6) and \
                    (w[1] - h / 2 + 1e-6 < p[1] < w[1] + h / 2 - 1e-6)
                assert not inside, (k, a, f)
    # seed eq. (19): node torques equal an independent Newton-Euler inverse dynamics
    qd_n, qdd_n = np.radians(_nodes(r, "joint_velocities_deg_s")), np.radians(_nodes(r, "joint_accelerations_deg_s2"))
    for k in range(len(q_n)):
        tau_ne = inverse_dynamics_ne(np.radians(q_n[k]), qd_n[k], qdd_n[k], body, task["box"]["mass"], grip)
        np.testing.assert_allclose(tau_n[k], tau_ne, atol=1e-5)
    # and the verification helper's independent checker (whole segments, floor, dense ID)
    assert check_result_constraints(r) == []
    # zero end velocities (the splines are clamped)
    np.testing.assert_allclose(qd_n[[0, -1]], 0.0, atol=1e-9)


def test_dense_torques_are_inverse_dynamics_of_dense_motion(case):
    task, body, r = case
    tr = r["trajectory"]
    t = np.asarray(tr["t"])
    assert len(t) >= 101 and np.allclose(np.diff(t), t[1] - t[0])
    q = np.radians(np.column_stack([tr["joint_angles_deg"][j] for j in JOINTS]))
    qd = np.gradient(q, t, axis=0, edge_order=2)
    qdd = np.gradient(qd, t, axis=0, edge_order=2)
    tau = np.column_stack([tr["joint_torques_Nm"][j] for j in JOINTS])
    for k in range(5, len(t) - 5, 10):  # interior samples: finite differences are accurate there
        g = r["model"]["box_grip_m"]
        tau_ne = inverse_dynamics_ne(q[k], qd[k], qdd[k], body, task["box"]["mass"], (g["x"], g["y"]))
        np.testing.assert_allclose(tau[k], tau_ne, atol=0.02 * np.abs(tau).max())


def test_result_shape_matches_contract(seed_result):
    r = seed_result
    for k in ("task", "model", "solver", "trajectory", "nodes", "analysis"):
        assert k in r
    tr = r["trajectory"]
    n = len(tr["t"])
    assert set(tr["points"]) == {"ankle", "knee", "hip", "shoulder", "elbow", "wrist"}
    assert {b["name"] for b in r["model"]["bodies"]} == set(tr["body_com"]) == set(tr["body_angle_deg"])
    assert len(tr["box_corners"]) == n and len(tr["box_corners"][0]) == 4
    np.testing.assert_allclose(np.asarray(tr["box_corners"]).mean(axis=1), tr["box_com"], atol=1e-12)
    np.testing.assert_allclose(np.asarray(tr["com"])[:, 0], tr["tma"])
    assert len(r["nodes"]["t"]) == 10
    assert r["solver"]["objective_name"] == "human_lift" and r["solver"]["objective_weights"]["dynamic_effort"] > 0
    assert r["solver"]["constraint_violation"] < 1e-6


def test_deterministic_and_cached(seed_result):
    again = solve_task(SEED_TASK)
    assert again["solver"]["solver_reused"] and again["solver"]["build_time_s"] == 0.0
    assert again["nodes"] == seed_result["nodes"]


def test_progress_callback_reports_iterations():
    seen = []
    solve_task(SEED_TASK, progress=seen.append)
    assert seen and [s["iteration"] for s in seen] == list(range(len(seen)))
    assert all(np.isfinite(s["objective"]) and s["inf_pr"] >= 0 for s in seen)
    assert seen[-1]["inf_pr"] < 1e-6


@pytest.mark.parametrize("objective", ["dynamic_effort", "tma_constraint",
                                       {"weights": {"ankle_torque": 1.0, "dynamic_effort": 0.5}}])
def test_each_objective_solves(objective):
    task = dict(copy.deepcopy(SEED_TASK), objective=objective)
    r = solve_task(task)
    assert r["solver"]["success"]
    if objective == "tma_constraint":
        # heel <= TMA <= toe is imposed at the time sequences; read TMA there off the dense series
        tma_nodes = np.interp(r["nodes"]["t"], r["trajectory"]["t"], r["trajectory"]["tma"])
        assert (tma_nodes >= r["model"]["heel_x"] - 2e-3).all() and (tma_nodes <= r["model"]["toe_x"] + 2e-3).all()


def test_unreachable_is_refused_before_solving(monkeypatch):
    import liftsim.solve as solve_mod

    monkeypatch.setattr(solve_mod, "get_solver", lambda key: pytest.fail("solver was built"))
    task = dict(copy.deepcopy(SEED_TASK), end={"x": 1.5, "y": 2.0})
    with pytest.raises(TaskUnreachable) as exc:
        solve_task(task)
    assert exc.value.field == "end" and "reach" in str(exc.value)
    task = dict(copy.deepcopy(SEED_TASK), start={"x": 0.4, "y": -0.2})
    with pytest.raises(TaskUnreachable) as exc:
        solve_task(task)
    assert exc.value.field == "start" and "floor" in str(exc.value)


def test_reach_check_is_conservative():
    """Targets just inside the stretched chain, or with the box resting on the floor, pass."""
    from liftsim.problem.reach import check_reach, max_reach_m

    reach = max_reach_m(SEED_BODY)
    assert reach == pytest.approx(0.50 + 0.46 + 0.66 + 0.32 + 0.30)
    for ang in np.radians([15, 45, 75, 90]):
        r = reach - 1e-6
        task = dict(copy.deepcopy(SEED_PRESET_TASK), end={"x": r * np.cos(ang), "y": r * np.sin(ang)})
        check_reach(task)
    on_floor = dict(copy.deepcopy(SEED_PRESET_TASK),
                    start={"x": 0.5, "y": SEED_TASK["box"]["height"] / 2 - SEED_BODY.ankle_height})
    check_reach(on_floor)


# ---- warm start (solve_task(..., initial_guess=previous_result)) ----
PERTURBED = dict(copy.deepcopy(SEED_TASK), box=dict(SEED_TASK["box"], mass=9.5), end=dict(SEED_TASK["end"], y=1.35))


def test_warm_start_from_seed_converges_in_fewer_iterations(seed_result):
    cold = solve_task(PERTURBED)
    warm = solve_task(PERTURBED, initial_guess=seed_result)
    c, w = cold["solver"], warm["solver"]
    assert c["initial_guess"] == "ik" and w["initial_guess"] == "warm:x_opt" and "initial_guess_note" not in w
    assert w["success"] and len(w["attempts"]) == 1 and w["attempts"][0]["initial_guess"] == "warm:x_opt"
    assert w["iterations"] < c["iterations"], (w["iterations"], c["iterations"])
    assert check_result_constraints(warm) == []
    # (not asserted: the same local minimum; warm and cold need not land in the same basin)
    # deterministic: same task + same guess -> the same result bit for bit
    again = solve_task(PERTURBED, initial_guess=seed_result)
    assert again["solver"]["x_opt"] == w["x_opt"] and again["nodes"] == warm["nodes"]
    assert again["trajectory"] == warm["trajectory"]


def test_warm_start_of_another_structure_falls_back_to_the_cold_guess(seed_result):
    task = dict(copy.deepcopy(SEED_TASK), objective="tma_constraint")  # another structure key
    cold = solve_task(task)
    fell_back = solve_task(task, initial_guess=seed_result)
    s = fell_back["solver"]
    assert s["initial_guess"] == "ik" and "structure key" in s["initial_guess_note"]
    assert repr(structure_key(task)) in s["initial_guess_note"] and "tma_constraint" in structure_key(task)
    assert "cold (IK) guess used" in s["initial_guess_note"]
    assert fell_back["nodes"] == cold["nodes"] and s["iterations"] == cold["solver"]["iterations"]
    no_x = copy.deepcopy(seed_result)
    del no_x["solver"]["x_opt"]
    s = solve_task(SEED_TASK, initial_guess=no_x)["solver"]
    assert s["initial_guess"] == "ik" and "no solver.x_opt" in s["initial_guess_note"]
    assert s["x_opt"] == seed_result["solver"]["x_opt"]  # the default path, unchanged


def test_dense_accelerations_and_the_l5s1_load_at_the_hip_limit(seed_result):
    # the dense accelerations are the derivative of the dense velocities (interior samples), and
    # with L5/S1 moved to the hip the top-down L5/S1 moment is the engine's hip torque
    from liftsim.analysis.low_back import low_back
    from liftsim.analysis.lumbar import published_split

    tr = seed_result["trajectory"]
    t = np.asarray(tr["t"])
    qd = np.column_stack([tr["joint_velocities_deg_s"][j] for j in JOINTS])
    qdd = np.column_stack([tr["joint_accelerations_deg_s2"][j] for j in JOINTS])
    fd = np.gradient(qd, t, axis=0, edge_order=2)
    np.testing.assert_allclose(qdd[5:-5], fd[5:-5], atol=0.02 * np.abs(qdd).max())
    lb = low_back(seed_result, split=published_split(0.0))
    hip = np.asarray(tr["joint_torques_Nm"]["hip"])
    np.testing.assert_allclose(lb["moment_Nm"], hip, atol=1e-6 * np.abs(hip).max())
    np.testing.assert_allclose(lb["static_moment_Nm"], tr["joint_torques_static_Nm"]["hip"], atol=1e-6 * np.abs(hip).max())
    assert seed_result["analysis"]["low_back"]["site"] == "L5/S1"


def test_result_validates_against_the_published_result_schema(seed_result):
    """openapi.yaml's `Result` (liftsim/result_schema.py) describes what the engine returns."""
    from liftsim.result_schema import Result

    doc = Result.model_validate(json.loads(json.dumps(seed_result)))
    assert doc.solver.structure_key == seed_result["solver"]["structure_key"]
    assert len(doc.trajectory.joint_angles_deg.hip) == len(seed_result["trajectory"]["t"])
    assert doc.analysis.niosh.LI == seed_result["analysis"]["niosh"]["LI"]
    assert doc.model_extra == {k: v for k, v in seed_result.items() if k not in Result.model_fields}
