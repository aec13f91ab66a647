"""A solve that fails says why: the status and the constraint groups still violated."""

import pytest

from liftsim.problem.errors import SolveFailed
from liftsim.problem.task import SEED_TASK
from liftsim.solve import solve_task


def test_infeasible_task_names_the_violated_constraint():
    # Within the chain's reach (so the reach check lets it through) but too far forward to
    # hold: the optimiser cannot place the wrist at the start target.
    task = dict(SEED_TASK, start={"x": 1.3, "y": 0.3})
    with pytest.raises(SolveFailed) as err:
        solve_task(task)
    msg = str(err.value)
    assert "Infeasible" in msg or "Iterations" in msg
    assert "still violated: wrist_start_m" in msg
    assert err.value.result["solver"]["success"] is False
    # a failed result carries its analysis too, computed from its own trajectory
    from liftsim.analysis import analyse

    failed = err.value.result
    assert failed["analysis"]["summary"] == analyse({k: v for k, v in failed.items() if k != "analysis"})["summary"]


def test_violations_are_ranked_in_their_units_not_as_numbers():
    """Half a metre off the wrist target ranks above 3.9 N·m of inverse-dynamics residual
    (two units of a couple of N·m), which ranks above a hundredth of a radian (0.57°)."""
    from liftsim.failure_reasons import worst_violations

    viol = {"inverse_dynamics_Nm": 3.9, "wrist_start_m": 0.519, "rom_rad": 0.01, "floor_m": 0.0}
    words = worst_violations({"solver": {"constraint_violations": viol}})
    assert words == "; still violated: wrist_start_m by 0.519, inverse_dynamics_Nm by 3.9, rom_rad by 0.01"
