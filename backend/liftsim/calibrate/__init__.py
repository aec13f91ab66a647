"""Calibration of the objective's weights to measured lifts (inverse optimal control).

The names below load on first use: `liftsim.calibrate.search` and `.trials` stay importable
without the solver (the worker's parent process drives calibration jobs with them)."""

from importlib import import_module

_WHERE = {"calibrate": "fit", "folds_of": "trials", "leave_one_out": "fit", "loss": "fit", "trial_errors": "fit",
          "Trial": "trials", "predict": "inner"}

__all__ = sorted(_WHERE)


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module 'liftsim.calibrate' has no attribute {name!r}")
    return getattr(import_module(f"liftsim.calibrate.{_WHERE[name]}"), name)
