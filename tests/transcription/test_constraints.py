"""The smooth collision margin (problem/constraints.py) against a brute-force penetration test."""

import casadi as ca
import numpy as np

from liftsim.model import kinematics as kin
from liftsim.model.body import SEED_BODY, body_param_vector
from liftsim.problem import constraints as con
from liftsim.problem.task import SEED_TASK, parse_task

TASK = parse_task({**SEED_TASK, "grip": "wrist"})  # the brute-force check below puts the box at the wrist
P = con.task_param_vector(TASK, SEED_BODY, (1.0, 0.1, 1e-4))
PB = body_param_vector(SEED_BODY)
D, H = TASK.box.depth, TASK.box.height


def _brute_penetration(q):
    """Deepest point of the shank, thigh, trunk, head axes inside the box, by dense sampling."""
    pts = np.asarray(kin.joint_positions(q, PB))
    phi_tr = np.asarray(kin.segment_angles(q)).ravel()[2]
    top = pts[:, 3] + 0.12 * np.array([np.cos(phi_tr), np.sin(phi_tr)])
    w = pts[:, 5]
    worst = -np.inf
    for a, b in ((pts[:, 0], pts[:, 1]), (pts[:, 1], pts[:, 2]), (pts[:, 2], pts[:, 3]), (pts[:, 3], top)):
        s = np.linspace(0, 1, 200)[:, None]
        p = a + s * (b - a)
        depth = np.minimum.reduce([p[:, 0] - (w[0] - D / 2), (w[0] + D / 2) - p[:, 0],
                                   p[:, 1] - (w[1] - H / 2), (w[1] + H / 2) - p[:, 1]])
        worst = max(worst, depth.max())
    return worst


def test_margins_are_conservative_and_detect_every_penetration():
    rng = np.random.default_rng(5)
    n_pen = 0
    for _ in range(120):
        q = rng.uniform([-0.8, -0.2, -0.5, -1.0, 0.0], [0.35, 2.3, 2.1, 3.1, 2.6])
        smooth = np.asarray(con.collision_margins(q, ca.DM(P))).ravel()[: len(con.COLLISION_SEGMENTS)]
        exact = con.collision_margins_exact(q, P)[: len(con.COLLISION_SEGMENTS)]
        assert (smooth <= exact + 1e-12).all()  # never optimistic
        assert (exact - smooth).max() < 0.02  # and at most ~2 cm conservative
        pen = _brute_penetration(q)
        if pen > 1e-3:
            n_pen += 1
            assert exact.min() < 0 and smooth.min() < 0
        if exact.min() > 1e-9:
            assert pen <= 1e-9
    assert n_pen > 5  # the sample really exercised penetrating postures
