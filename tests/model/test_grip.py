"""The grip: a box whose centre is off the wrist (task `grip`, model/dynamics.py grip_torques).

Checked against two independent references: the recursive Newton–Euler of
model/newton_euler.py, which applies the box's moment r × F at the wrist and shares no code with
the Lagrangian route, and a hand-worked static case."""

import numpy as np
import pytest

from liftsim.model.body import SEED_BODY, body_param_vector
from liftsim.model.dynamics import grip_torques, inverse_dynamics
from liftsim.model.newton_euler import evaluate_ne, inverse_dynamics_ne
from liftsim.model.subjects import body_for_subject
from liftsim.result import evaluate


@pytest.mark.parametrize("grip", [(0.0, 0.0), (0.1, -0.13), (-0.05, 0.2)])
def test_lagrangian_with_grip_equals_newton_euler(grip):
    body = body_for_subject({"stature_m": 1.6, "mass_kg": 55.0})
    p = body_param_vector(body)
    rng = np.random.default_rng(11)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-0.5, 1.5, 5), rng.normal(0, 2, 5), rng.normal(0, 10, 5)
        tau = np.asarray(inverse_dynamics(q, qd, qdd, p, 12.0) + grip_torques(q, qd, qdd, p, 12.0, grip)).ravel()
        np.testing.assert_allclose(inverse_dynamics_ne(q, qd, qdd, body, 12.0, grip), tau, rtol=1e-10, atol=1e-9)


def test_batch_evaluations_agree_with_a_grip():
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.uniform(-0.5, 1.5, (6, 5)), rng.normal(0, 2, (6, 5)), rng.normal(0, 10, (6, 5))
    a = evaluate(q, qd, qdd, body_param_vector(SEED_BODY), 9.0, (0.08, -0.1))
    b = evaluate_ne(q, qd, qdd, SEED_BODY, 9.0, (0.08, -0.1))
    for k in ("tau", "tau_static"):
        np.testing.assert_allclose(b[k], a[k], rtol=1e-10, atol=1e-9, err_msg=k)


def test_static_elbow_moment_of_a_box_ahead_of_the_wrist():
    """Upper arm hanging, forearm horizontal forward (q = 0, 0, 0, 0, 90°), at rest: the box's
    weight m g at r_x ahead of the wrist adds m g r_x to every joint's moment about its own axis
    (the load's line of action moves forward by r_x), with each joint's sign of A[4]; r_y adds
    nothing at rest (a vertical force has no moment arm from a vertical offset)."""
    p = body_param_vector(SEED_BODY)
    q = np.radians([0.0, 0.0, 0.0, 0.0, 90.0])
    z = np.zeros(5)
    m, g, rx = 10.0, SEED_BODY.gravity, 0.1
    extra = np.asarray(grip_torques(q, z, z, p, m, (rx, -0.2))).ravel()
    np.testing.assert_allclose(extra, m * g * rx * np.array([-1, 1, -1, 1, 1]), rtol=1e-12)
    elbow_at_wrist = float(inverse_dynamics(q, z, z, p, m)[4])
    # the box at the wrist: the forearm's length is the box's moment arm about the elbow
    forearm = SEED_BODY.segment("forearm")
    np.testing.assert_allclose(elbow_at_wrist, m * g * forearm.length + forearm.mass * g * forearm.com, rtol=1e-9)
