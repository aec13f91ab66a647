"""Centre of pressure (analysis.balance.centre_of_pressure) against independent references:
held still, the CoP is the COM of body and box together (statics); over a lift that starts and
ends at rest the vertical reaction averages to the weight (momentum balance)."""

import copy

import numpy as np
import pytest

from liftsim.analysis.balance import centre_of_pressure
from liftsim.problem.task import SEED_TASK
from liftsim.solve import solve_task


@pytest.fixture(scope="module")
def result():
    return solve_task(SEED_TASK)


@pytest.mark.parametrize("k", [0, 60, 120])
def test_still_posture_cop_is_the_com_of_body_and_box(result, k):
    """Every sample replaced by sample k (no motion) with the static ankle torque there (gravity
    of body and box, from the engine's own statics): the CoP must be the system COM x."""
    r = copy.deepcopy(result)
    tr = r["trajectory"]
    n = len(tr["t"])
    for name in tr["body_com"]:
        tr["body_com"][name] = [tr["body_com"][name][k]] * n
    tr["box_com"] = [tr["box_com"][k]] * n
    tr["joint_torques_Nm"]["ankle"] = [tr["joint_torques_static_Nm"]["ankle"][k]] * n
    cp = centre_of_pressure(r)
    masses = {b["name"]: b["mass"] for b in r["model"]["bodies"]}
    x = sum(masses[b] * tr["body_com"][b][k][0] for b in masses) + r["model"]["box_mass"] * tr["box_com"][k][0]
    x /= sum(masses.values()) + r["model"]["box_mass"]
    np.testing.assert_allclose(cp["cop_x_m"], x, atol=1e-9)
    np.testing.assert_allclose(cp["system_com_x_m"], x, atol=1e-12)


def test_vertical_reaction_averages_to_the_weight(result):
    """Starting and ending at rest, the mean vertical ground reaction over the lift is the weight
    of body and box (momentum is the same at both ends)."""
    cp = centre_of_pressure(result)
    t = np.asarray(result["trajectory"]["t"])
    M = sum(b["mass"] for b in result["model"]["bodies"]) + result["model"]["box_mass"]
    mean = np.trapezoid(cp["vertical_reaction_N"], t) / t[-1]
    assert mean == pytest.approx(M * result["model"]["gravity"], rel=2e-3)


def test_balance_reports_cop_inside_the_feet_for_the_default_lift(result):
    b = result["analysis"]["balance"]
    assert b["min_cop_margin_m"] == pytest.approx(min(b["cop_margin_m"]))
    assert b["cop_inside_throughout"] == (b["min_cop_margin_m"] >= 0)
    assert b["cop_inside_throughout"]


def test_the_ankle_objective_keeps_the_cop_near_the_ankle():
    """The seed's ankle-torque objective keeps the ankle torque, hence the CoP offset, small."""
    b = solve_task({**SEED_TASK, "objective": "ankle_torque"})["analysis"]["balance"]
    assert b["cop_inside_throughout"] and max(abs(x) for x in b["cop_x_m"]) < 0.05
