"""Paper transcription with limit_checks "dense": torque limits (and ROM) also enforced on the
inverse-dynamics torque, and the body–box collision imposed, at 27 check times between the 10
time sequences, same 75 variables. Also the dense-clearance diagnostic of every result against a
brute-force clearance computed here from the result JSON alone.

Two tasks where node-only checks break a limit between the sequences: the seed lift with a
34 kg box (default body: knee and hip torque over their limits), and the seed preset with a
25 kg box (the box enters the body)."""

import copy

import numpy as np
import pytest
from _constraint_check import check_result_constraints

from liftsim.model.body import JOINTS
from liftsim.model.newton_euler import inverse_dynamics_ne
from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK, normalise_task, task_body
from liftsim.solve import solve_task, structure_key
from liftsim.transcription.paper import check_times_normalised

# at the strength limit: node-only checks exceed it by 5 % between the sequences. (38 kg before
# the centre of pressure was held; with it, 38 kg is beyond what the default body can lift with
# its limits held at the 27 check times too, and the solve says so.)
HEAVY = dict(copy.deepcopy(SEED_TASK), box={**SEED_TASK["box"], "mass": 34.0})
COLLIDING = dict(copy.deepcopy(SEED_PRESET_TASK), box={**SEED_TASK["box"], "mass": 25.0})


def _checks(task: dict, checks: str) -> dict:
    return dict(copy.deepcopy(task), transcription={"kind": "paper", "limit_checks": checks})


DENSE = _checks(HEAVY, "dense")


@pytest.fixture(scope="module")
def dense_result():
    return solve_task(DENSE)


@pytest.fixture(scope="module")
def nodes_result():
    return solve_task(_checks(HEAVY, "nodes"))


@pytest.fixture(scope="module")
def colliding_results():
    return {c: solve_task(_checks(COLLIDING, c)) for c in ("nodes", "dense")}


def _brute_clearance(result: dict, n_points: int = 21, step_deg: float = 0.1) -> tuple[float, float]:
    """(min signed clearance m, its time s) of the shank, thigh, trunk and head axes against the
    box, from `trajectory.points`, `body_angle_deg`, `box_corners` and the head length only.
    Points sampled along each segment and the 4 box corners are projected on unit directions u
    every `step_deg`; for two convex sets the signed distance is max_u (min_box u·c − max_seg u·p):
    the Euclidean gap when apart, minus the penetration depth (smallest translation that
    separates them) when they overlap. (The deepest sampled point inside the box would not do:
    where a segment cuts a box corner that depth is smaller than the penetration depth.)
    Direction sampling under-estimates by ≤ ~0.5 m · (step/2) ≈ 0.4 mm."""
    tr = result["trajectory"]
    pts = {k: np.asarray(v) for k, v in tr["points"].items()}
    head_len = next(b["length"] for b in result["model"]["bodies"] if b["name"] == "head")
    phi = np.radians(np.asarray(tr["body_angle_deg"]["trunk"]))
    top = pts["shoulder"] + head_len * np.column_stack([np.cos(phi), np.sin(phi)])
    ends = [(pts["ankle"], pts["knee"]), (pts["knee"], pts["hip"]), (pts["hip"], pts["shoulder"]),
            (pts["shoulder"], top)]
    th = np.radians(np.arange(0.0, 360.0, step_deg))
    U = np.column_stack([np.cos(th), np.sin(th)])
    lam = np.linspace(0.0, 1.0, n_points)[:, None]
    corners = np.asarray(tr["box_corners"])  # (n, 4, 2)

    def signed_distance(seg_points, box_corners):
        return float(((box_corners @ U.T).min(axis=0) - (seg_points @ U.T).max(axis=0)).max())

    clear = np.array([min(signed_distance(a[k] + lam * (b[k] - a[k]), corners[k]) for a, b in ends)
                      for k in range(len(tr["t"]))])
    k = int(np.argmin(clear))
    return float(clear[k]), float(tr["t"][k])


def test_default_is_adaptive_seed_is_nodes_and_dense_is_another_structure():
    assert normalise_task(SEED_TASK)["transcription"] == {"kind": "paper", "limit_checks": "adaptive"}
    assert normalise_task(SEED_PRESET_TASK)["transcription"] == {"kind": "paper", "limit_checks": "nodes"}
    assert structure_key(SEED_PRESET_TASK) == "paper/10/weighted"
    assert structure_key(SEED_TASK) == "paper/10/weighted/adaptive"
    assert structure_key(DENSE) == "paper/10/weighted/dense"
    s = check_times_normalised()
    assert len(s) == 27 and (0 < s).all() and (s < 1).all()
    assert not np.isin(np.round(s * 9, 9), np.arange(10)).any()  # strictly between the sequences


def test_dense_limits_hold_between_the_sequences(dense_result):
    r = dense_result
    s = r["solver"]
    assert s["success"] and s["n_variables"] == 75 and s["n_limit_check_times"] == 27
    assert s["limit_checks"] == "dense" and s["structure_key"] == "paper/10/weighted/dense"
    assert s["constraint_violations"]["torque_checks_Nm"] < 1e-3
    assert check_result_constraints(r) == []
    # on the result's 121 dense samples (not the check times): |τ|/limit ≤ 1 + 1 %
    assert max(s["peak_dense_torque_over_limit"].values()) <= 1.01, s["peak_dense_torque_over_limit"]
    # the same, recomputed independently (Newton–Euler on the dense angles, FD velocities)
    body = task_body(DENSE)
    t = np.asarray(r["trajectory"]["t"])
    q = np.radians(np.column_stack([r["trajectory"]["joint_angles_deg"][j] for j in JOINTS]))
    qd = np.gradient(q, t, axis=0, edge_order=2)
    qdd = np.gradient(qd, t, axis=0, edge_order=2)
    tau = np.array([inverse_dynamics_ne(q[k], qd[k], qdd[k], body, DENSE["box"]["mass"]) for k in range(len(t))])
    lo = np.array([body.joint_torque_limits_Nm[j][0] for j in JOINTS])
    hi = np.array([body.joint_torque_limits_Nm[j][1] for j in JOINTS])
    ratio = np.where(tau >= 0, tau / hi, tau / lo)[2:-2]  # FD ends are one-sided
    assert ratio.max() <= 1.02, ratio.max(axis=0)


def test_dense_checks_cost_objective_against_nodes_only(dense_result, nodes_result):
    nodes = nodes_result["solver"]
    dense = dense_result["solver"]
    # the node-only solution exceeds a torque limit between sequences ...
    assert max(nodes["peak_dense_torque_over_limit"].values()) > 1.02, nodes["peak_dense_torque_over_limit"]
    # ... the dense problem adds constraints, so its solution is feasible for the node-only
    # problem and cannot beat the node-only global minimum; the two local minima compare so too
    assert dense["objective"] >= nodes["objective"] - 1e-8


def test_dense_checks_keep_the_box_out_of_the_body_between_the_sequences(colliding_results):
    s = colliding_results["dense"]["solver"]
    assert s["success"] and s["constraint_violations"]["collision_checks_m"] == 0.0
    # The smooth margin ≥ 0 at the 10 sequences and the 27 check times implies an exact clearance
    # ≥ 0 there (the smooth margin never exceeds the exact one); between check times (T/36 apart)
    # the segments move a few mm at most, so on the 121 dense samples (not at the check times) we
    # allow a residual penetration of 2 mm. Node-only checks leave a gap there (next test).
    assert s["min_dense_clearance_m"] >= -0.002, (s["min_dense_clearance_m"], s["min_dense_clearance_t_s"])
    assert _brute_clearance(colliding_results["dense"])[0] >= -0.002
    # node mode: collision holds at the sequences, yet the box enters the body between them
    n = colliding_results["nodes"]["solver"]
    assert n["constraint_violations"]["collision_m"] == 0.0 and n["min_dense_clearance_m"] < 0.0


def test_dense_clearance_diagnostic_matches_brute_force(colliding_results):
    s = colliding_results["nodes"]["solver"]
    brute, t_brute = _brute_clearance(colliding_results["nodes"])
    assert abs(s["min_dense_clearance_m"] - brute) <= 1e-3, (s["min_dense_clearance_m"], brute)
    assert s["min_dense_clearance_t_s"] == pytest.approx(t_brute, abs=0.011)  # same or next sample
    assert s["min_dense_clearance_segment"] in ("shank", "thigh", "trunk", "head")
