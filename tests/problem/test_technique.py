"""Task `technique`: the Stoop-Squat-Index (Schmid 2022) at lift-off, held by the solver."""

import numpy as np
import pytest
from pydantic import ValidationError

from liftsim.model.body import JOINTS
from liftsim.problem.task import SEED_TASK, normalise_task, parse_task
from liftsim.problem.technique import classify, stoop_squat_index
from liftsim.solve import solve_task


def _lift_off_deg(result):
    return [result["trajectory"]["joint_angles_deg"][j][0] for j in JOINTS]


def test_technique_is_normalised_and_validated():
    assert normalise_task(SEED_TASK)["technique"] == "free"
    assert normalise_task({**SEED_TASK, "technique": "squat"})["technique"] == "squat"
    with pytest.raises(ValidationError) as e:
        parse_task({**SEED_TASK, "technique": "semi-squat"})
    assert e.value.errors()[0]["loc"] == ("technique",)


def test_index_of_textbook_postures():
    # trunk upright over deeply bent knees: lean = ankle - knee + hip
    assert stoop_squat_index([30, 120, 100, 0, 0]) == pytest.approx(100 * 10 / 130)
    assert classify(stoop_squat_index([30, 120, 100, 0, 0])) == "squat"
    # straight legs, trunk horizontal: lean 90°, no knee flexion
    assert stoop_squat_index([-5, 0, 95, 0, 0]) == pytest.approx(100.0)
    assert classify(stoop_squat_index([-5, 0, 95, 0, 0])) == "stoop"
    assert stoop_squat_index([0, 0, 0, 0, 0]) is None


@pytest.mark.parametrize("technique, check", [("squat", lambda i: i <= 30 + 1e-4), ("stoop", lambda i: i >= 90 - 1e-4)])
def test_solver_gives_the_technique(technique, check):
    free = solve_task(SEED_TASK)
    res = solve_task({**SEED_TASK, "technique": technique})
    assert res["solver"]["success"]
    q0 = _lift_off_deg(res)
    idx = stoop_squat_index(q0)
    assert check(idx), (technique, idx, q0)
    assert 30 < stoop_squat_index(_lift_off_deg(free)) < 90  # the free lift is neither, so the row acts
    # same compiled solver: the technique is a parameter
    assert res["solver"]["structure_key"] == free["solver"]["structure_key"]
    knee_free, knee = _lift_off_deg(free)[1], q0[1]
    # the squat bends the knees further (109° against 33° free), the stoop straightens them (10°)
    assert (knee > knee_free + 5) if technique == "squat" else (knee < knee_free - 15)


def test_free_technique_changes_nothing():
    a = solve_task(SEED_TASK)
    b = solve_task({**SEED_TASK, "technique": "free"})
    assert a["solver"]["objective"] == b["solver"]["objective"]
    assert np.allclose(_lift_off_deg(a), _lift_off_deg(b))
