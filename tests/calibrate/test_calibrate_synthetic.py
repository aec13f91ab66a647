"""Calibration recovers known weights from "measurements" the model itself made with them.

The target is the prediction of a Millard 2017 stoop task under known log10-weights (effort
held at 1); the fit starts half a decade off in every weight. Nothing in the fit knows the
truth, so it can only pass if the outer loop and the warm inner solve find it again."""

import sys
from pathlib import Path

import pytest

from liftsim.calibrate import Trial, calibrate, loss, predict
from liftsim.calibrate.fit import weights_of

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _millard import millard  # noqa: E402

TRUTH = {"ankle_torque": -0.5, "joint_acceleration": -2.5, "neutral_posture": -1.5}
FREE = tuple(TRUTH)


@pytest.mark.slow
def test_recovers_known_weights():
    base = Trial.from_measurement("stoop1", millard(1))
    w_true = weights_of([TRUTH[k] for k in FREE], FREE, {"dynamic_effort": 1.0})
    phi, ok, _ = predict(Trial("truth", base.task, base.measured_phi_deg), w_true)
    assert ok
    synthetic = Trial("synthetic", base.task, phi)
    start = {k: v + 0.5 for k, v in TRUTH.items()}
    # 70 evaluations: with the centre of pressure held (the default's `balance`) 40 stop at a loss
    # of 0.41° with the posture weight 0.13 decade off; 70 reach 0.03° and 0.001 decade
    fit = calibrate([synthetic], free=FREE, start_log10=start, max_evals=70, step_log10=0.5)
    got = fit["log10_weights"]
    assert fit["start_loss_deg"] > 3.0  # the start is visibly wrong
    assert fit["loss_deg"] < 0.5
    # acceleration and posture are sharply identified (0.3 decade costs 2.4-4°); the ankle weight
    # only weakly (0.3 decade costs 0.4-0.5° next to effort)
    assert abs(got["joint_acceleration"] - TRUTH["joint_acceleration"]) < 0.1
    assert abs(got["neutral_posture"] - TRUTH["neutral_posture"]) < 0.1
    assert abs(got["ankle_torque"] - TRUTH["ankle_torque"]) < 0.25
    # the loss of the recovered weights, re-solved cold, is the fit's (not an artefact of the warm path)
    assert loss([Trial("cold", base.task, phi)], fit["weights"]) == pytest.approx(fit["loss_deg"], abs=0.3)
