"""The stored calibrated preset is what its numbers say: re-solving the trials it names with
`"objective": "calibrated"` (and each fold's weights on its held-out trial) reproduces the
stored in-sample and held-out errors."""

import sys
from pathlib import Path

import pytest

from liftsim.measure.compare import compare_lift
from liftsim.measure.task import extract_task, lift_phase
from liftsim.problem.objectives import calibrated_preset
from liftsim.solve import solve_task

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _millard import millard  # noqa: E402


def _mean_rmse(trial: str, **overrides) -> float:
    m = millard(int(trial.removeprefix("stoop")))
    ph = lift_phase(m)
    res = solve_task(extract_task(m, ph, **overrides))
    return compare_lift(res, m, ph, with_verdicts=False)["segment_angles"]["mean_rmse_deg"]


@pytest.mark.slow
def test_stored_fit_and_folds_are_reproduced():
    data = calibrated_preset()
    body = data["fitted_on"].get("body", "scaled")  # the body the fit's tasks had
    for trial, row in data["fit"]["per_trial"].items():
        got = _mean_rmse(trial, objective="calibrated", body=body)
        assert got == pytest.approx(row["mean_segment_rmse_deg"], abs=0.05)
    for fold in data["cross_validation"]["folds"]:
        assert fold["held_out"] in data["fitted_on"]["trials"]
        got = _mean_rmse(fold["held_out"], objective={"weights": fold["weights"]}, body=body)
        assert got == pytest.approx(fold["held_out_errors"]["mean_segment_rmse_deg"], abs=0.05)
    # the evidence the docs state: held out, the calibrated weights beat today's default and the seed preset
    held = data["cross_validation"]["mean_held_out_segment_rmse_deg"]
    default = sum(v["mean_segment_rmse_deg"] for v in data["comparison"]["default"].values()) / 3
    seed = sum(v["mean_segment_rmse_deg"] for v in data["comparison"]["seed"].values()) / 3
    assert held < default < seed
