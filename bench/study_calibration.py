"""The figures of docs/calibration.md: the calibration on the Millard stoops and on the larger
set, fitted and held out, default against calibrated; the synthetic set's weights recovered;
and which terms the fit frees (the basis).

    .venv/bin/python bench/study_calibration.py [--workers 2] [--part basis,millard,larger,synthetic]

Writes what it prints to docs/figures/calibration_study.md.

Held out, two figures each (calibrate/select.py):
- "screening": the fit's own, each fold's choice among the one search's evaluations made on its
  training trials only (the search's path saw every trial);
- "strict": every fold refitted from cold on its training trials alone (fit.leave_one_out),
  then its held-out trials predicted at its weights.
The default's held-out figure is its error on the same trials (the default is not fitted; but
it was chosen on the Millard stoops, bench/study_default_fit.py, so on those it is in-sample).
Errors: mean segment-angle RMSE over the lift (degrees), inner solves as calibrate/inner.py.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from calibration_sets import KNOWN_WEIGHTS, larger, millard, synthetic  # noqa: E402
from liftsim.calibrate import calibrate, leave_one_out  # noqa: E402
from liftsim.calibrate.fit import trial_errors  # noqa: E402
from liftsim.calibrate.search import FREE  # noqa: E402
from liftsim.problem.default_weights import HUMAN_LIFT_WEIGHTS  # noqa: E402


def _mean(errors: dict) -> float:
    return float(np.mean([e["mean_deg"] for e in errors.values() if not e["failed"]]))


def report(label: str, trials, workers: int, free=FREE, strict: bool = True) -> dict:
    t0 = time.perf_counter()
    fit = calibrate([t.fresh() for t in trials], free=free, max_evals=40, workers=workers)
    ho = fit["held_out"]
    if fit["default_evaluation"] is not None:  # the default's weights are a point of the basis: evaluated
        default_fit = _mean({k: {"failed": False, "mean_deg": v} for k, v in
                             fit["history"][fit["default_evaluation"]]["trial_mean_deg"].items()})
    else:  # a basis with a term the default does not use: the default solved on its own
        default_fit = _mean(trial_errors([t.fresh() for t in trials], HUMAN_LIFT_WEIGHTS))
        ho = {**ho, "default_held_out_deg": default_fit}  # not fitted, so held out = on every trial
    row = {"label": label, "n": len(trials), "fit_deg": _mean(fit["errors_at_best"]), "default_deg": default_fit,
           "screening_deg": ho["held_out_deg"], "default_held_out_deg": ho["default_held_out_deg"],
           "lambda": ho["lambda_deg"], "scheme": ho["scheme"], "weights": fit["log10_weights"],
           "walks": fit["walks"]["total"], "failed": fit["failures"]["failed_at_best"], "wall_s": fit["wall_time_s"],
           "default_better": fit["default_better"]}
    if strict:
        folds = leave_one_out(trials, workers=workers, free=free, max_evals=40)
        held = {k: e for f in folds for k, e in f["held_out_errors"].items()}
        row["strict_deg"] = _mean(held)
        row["strict_failed"] = sum(e["failed"] for e in held.values())
        row["strict_default_better"] = row["strict_deg"] >= ho["default_held_out_deg"]
    print(f"{label}: {len(trials)} trials, {row['scheme']}; default {default_fit:.2f} deg, fitted in-sample "
          f"{row['fit_deg']:.2f} deg; held out: screening {row['screening_deg']:.2f}"
          + (f", strict {row['strict_deg']:.2f} ({row['strict_failed']} failed)" if strict else "")
          + f" against the default's {row['default_held_out_deg']:.2f} deg; lambda {row['lambda']}; "
          f"default better: {row['default_better']}; walks {row['walks']}; failed at kept {sorted(row['failed'])}; "
          f"fit {row['wall_s']:.0f} s ({time.perf_counter() - t0:.0f} s with folds)", flush=True)
    print("   log10 weights: " + ", ".join(f"{k} {v:+.3f}" for k, v in row["weights"].items()), flush=True)
    return row


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--part", default="basis,millard,synthetic,larger")
    ap.add_argument("--skip-basis", type=int, default=0, help="leave out the first N bases of the basis part")
    args = ap.parse_args()
    parts = args.part.split(",")
    if "basis" in parts:  # the terms the fit frees: the default's, or one more (Millard, strictly held out)
        print("basis (Millard stoops; ankle torque and neutral posture start at 1e-3 of effort's weight):")
        for extra in ((), ("ankle_torque",), ("neutral_posture",))[args.skip_basis:]:
            report("  default's terms" + "".join(f" + {e}" for e in extra), millard(), args.workers, FREE + extra)
    if "millard" in parts:
        report("Millard stoops", millard(), args.workers)
    if "synthetic" in parts:
        row = report("synthetic lifts (known weights)", synthetic(), args.workers, strict=False)
        print("   known:         " + ", ".join(f"{k} {math.log10(KNOWN_WEIGHTS[k]):+.3f}" for k in row["weights"]))
    if "larger" in parts:
        report("larger set (Millard + synthetic)", larger(), args.workers)


if __name__ == "__main__":
    import figures

    with figures.tee(figures.FIGURES / "calibration_study.md", "Calibration: fitted and held out, default against calibrated",
                     "The calibration on the Millard stoops, on the synthetic lifts of known weights and on the larger set, "
                     "and which terms the fit frees (docs/calibration.md): mean segment-angle RMSE over the lift, degrees; "
                     "held out \"screening\" and \"strict\" as the script's docstring says."):
        main()
