"""The objective basis after the neutral-posture term joined it: every existing objective keeps
its numbers, the new weights are parameters of the same compiled solver."""

import casadi as ca
import numpy as np
import pytest

from liftsim.problem import constraints as con
from liftsim.problem import objectives as obj
from liftsim.problem.task import SEED_TASK, parse_task, task_body


def _P(weights):
    task = parse_task(SEED_TASK)
    return con.task_param_vector(task, task_body(task), weights)


Z = (0.0,) * (len(obj.TERMS) - 4)  # the terms added after the posture term, unused by these


def test_existing_objectives_keep_their_weights():
    assert obj.objective_spec("ankle_torque").weights == (1.0, 0.1, 1e-4, 0.0) + Z
    assert obj.objective_spec("dynamic_effort").weights == (0.0, 1.0, 1e-4, 0.0) + Z
    assert obj.objective_spec("tma_constraint").weights == (0.0, 1.0, 1e-4, 0.0) + Z
    assert obj.objective_spec({"weights": {"ankle_torque": 2.0}}).weights == (2.0, 0.2, 1e-4, 0.0) + Z
    assert obj.objective_spec({"weights": {"ankle_torque": 1, "dynamic_effort": 0.5}}).weights == (1.0, 0.5, 1e-4, 0.0) + Z
    assert obj.objective_spec("ankle_torque").reported_weights() == {
        "ankle_torque": 1.0, "dynamic_effort": 0.1, "joint_acceleration": 1e-4}


def test_running_cost_is_the_old_sum_plus_the_posture_term():
    rng = np.random.default_rng(3)
    tau, qdd, q = rng.normal(0, 50, 5), rng.normal(0, 3, 5), rng.normal(0, 0.7, 5)
    P = _P((0.7, 0.3, 2e-4, 0.05))
    s = P[con.PARAM_INDEX["tau_scale"]]
    T = P[con.PARAM_INDEX["duration"]][0]
    old = 0.7 * (tau[0] / s[0]) ** 2 + 0.3 * np.sum((tau / s) ** 2) + 2e-4 * np.sum((qdd * T**2) ** 2)
    assert float(ca.DM(obj.running_cost(tau, qdd, P))) == pytest.approx(old, rel=1e-12)  # no q: old terms only
    rom = P[con.PARAM_INDEX["rom"]]
    r = rom[5:] - rom[:5]  # the posture term is range-normalised (Marler et al. 2005)
    assert float(ca.DM(obj.running_cost(tau, qdd, P, q))) == pytest.approx(old + 0.05 * np.sum((q / r) ** 2), rel=1e-12)
    P3 = _P((0.7, 0.3, 2e-4))  # a 3-weight vector leaves the posture weight at 0
    assert float(ca.DM(obj.running_cost(tau, qdd, P3, q))) == pytest.approx(old, rel=1e-12)


def test_explicit_acceleration_weight_is_not_secondary():
    spec = obj.objective_spec({"weights": {"dynamic_effort": 1, "joint_acceleration": 3e-3, "neutral_posture": 0.02}})
    assert spec.weights == (0.0, 1.0, 3e-3, 0.02) + Z
    assert spec.secondary_term["terms"] == {}
    assert spec.reported_weights()["neutral_posture"] == 0.02


def test_calibrated_preset_is_stored_data():
    data = obj.calibrated_preset()
    spec = obj.objective_spec("calibrated")
    assert spec.name == "calibrated" and spec.family == "weighted"
    assert spec.weights == tuple(float(data["weights"].get(k, 0.0)) for k in obj.TERMS)
    assert data["fitted_on"] and data["fit"]["mean_segment_rmse_deg"] > 0
    assert parse_task({**SEED_TASK, "objective": "calibrated"}).objective == "calibrated"
