"""Calibration of the objective's weights to measured lifts (inverse optimal control)."""

from liftsim.calibrate.fit import calibrate, folds_of, leave_one_out, loss, trial_errors
from liftsim.calibrate.inner import Trial, predict

__all__ = ["Trial", "calibrate", "folds_of", "leave_one_out", "loss", "predict", "trial_errors"]
