"""Calibration of the objective to the Millard 2017 stoops, with leave-one-trial-out
cross-validation (docs/measurements.md, "Calibration").

1. Fits the free log10-weights (calibrate/search.py FREE unless --free; dynamic effort held
   at 1) on all three trials and prints the wall time (goal ≤ 2 min on the 2-core machine).
2. Leave one trial out: fits on the other two, never on the held-out one.
3. Re-solves every trial with `solve_task` (cold, the full result path) and compares it with
   `compare_lift`: per trial and per angle the RMSE of the seed preset, today's default,
   dynamic effort, the calibrated weights in-sample, and the fold's weights held out.
`--write` stores the full fit as the `"calibrated"` preset (backend/liftsim/calibrate/calibrated.json).

`--speed N` instead times one fit on N recordings (40 evaluations unless --max-evals), serial
and with `--workers` processes, in one run, and checks that both give the same history. Only
three Millard trials exist, so beyond them the recordings are SYNTHETIC variants of those
three, each labelled by what was changed: the task's duration scaled (the measured angles are
on normalised time, so they stay a plausible target), the box mass changed, or the wrist
targets moved. They measure speed, not the model's fidelity.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "backend"))

from liftsim.calibrate import Trial, calibrate, leave_one_out  # noqa: E402
from liftsim.calibrate.search import END_POSTURE_WEIGHT, FREE  # noqa: E402
from liftsim.cli.calibrate import FitProgress  # noqa: E402
from liftsim.measure import from_json  # noqa: E402
from liftsim.measure.compare import compare_lift  # noqa: E402
from liftsim.measure.format import JOINTS, SEGMENTS  # noqa: E402
from liftsim.measure.task import extract_task, lift_phase  # noqa: E402
from liftsim.problem.objectives import CALIBRATED_PRESET  # noqa: E402
from liftsim.solve import solve_task  # noqa: E402

TRIALS = {f"stoop{n}": HERE / "data" / "millard2017" / f"stoop{n}.json" for n in (1, 2, 3)}
SOURCE = ("Millard, Sreenivasa & Mombaur 2017, Front. Robot. AI 4:41 (MIT), bench/data/millard2017: "
          "stoop lifts of a 15 kg box, one subject (1.73 m, 81.68 kg)")


def _row(stem, label, c, status=""):
    seg, jt = c["segment_angles"], c["joint_angles"]
    print(f"{stem:<7} {label:<20}" + "".join(f"{seg['per_angle'][s]['rmse']:8.1f}" for s in SEGMENTS)
          + f"{seg['mean_rmse_deg']:7.1f}  |" + "".join(f"{jt['per_angle'][j]['rmse']:7.1f}" for j in JOINTS)
          + f"{jt['mean_rmse_deg']:7.1f} {status}")


def _summary(c):
    return {"segment_rmse_deg": {s: c["segment_angles"]["per_angle"][s]["rmse"] for s in SEGMENTS},
            "mean_segment_rmse_deg": c["segment_angles"]["mean_rmse_deg"],
            "joint_rmse_deg": {j: c["joint_angles"]["per_angle"][j]["rmse"] for j in JOINTS},
            "mean_joint_rmse_deg": c["joint_angles"]["mean_rmse_deg"],
            "end_error_deg": {j: c["joint_angles"]["per_angle"][j]["end_error"] for j in ("knee", "hip")}}


# the synthetic variants of each Millard trial (label: task changes), cycled until N recordings
VARIANTS = (("duration x0.85", lambda t: {"duration": round(t["duration"] * 0.85, 4)}),
            ("duration x1.15", lambda t: {"duration": round(t["duration"] * 1.15, 4)}),
            ("box +3 kg", lambda t: {"box": {**t["box"], "mass": t["box"]["mass"] + 3.0}}),
            ("targets 3 cm nearer", lambda t: {"start": {**t["start"], "x": t["start"]["x"] - 0.03},
                                               "end": {**t["end"], "x": t["end"]["x"] - 0.03}}))


def recordings(trials: list[Trial], n: int) -> list[Trial]:
    """The Millard trials, then labelled synthetic variants of them, n in all."""
    out = [t.fresh() for t in trials]
    for label, change in VARIANTS:
        for t in trials:
            if len(out) < n:
                out.append(Trial(f"{t.name} SYNTHETIC {label}", {**t.task, **change(t.task)}, t.measured_phi_deg,
                                 t.subject))
    if len(out) < n:
        raise SystemExit(f"--speed: at most {len(out)} recordings ({len(trials)} trials x {1 + len(VARIANTS)})")
    return out[:n]


def speed(trials: list[Trial], n: int, max_evals: int, workers: int) -> None:
    import os

    recs = recordings(trials, n)
    print(f"calibration speed: {n} recordings ({sum('SYNTHETIC' in t.name for t in recs)} synthetic), "
          f"{max_evals} evaluations, load average {os.getloadavg()[0]:.1f} (2 cores)", flush=True)
    fits = {}
    for w in (1, workers):
        fits[w] = calibrate([t.fresh() for t in recs], max_evals=max_evals, workers=w,
                            progress=FitProgress(label=f"  [{w} worker(s)] "))
    for w, fit in fits.items():
        print(f"{w} worker(s): wall {fit['wall_time_s']:.1f} s, {fit['evaluations']} evaluations, "
              f"{fit['inner_solves']} inner solves ({fit['cold_inner_solves']} cold), loss {fit['loss_deg']:.3f} deg, "
              f"failed at best: {sorted(fit['failures']['failed_at_best']) or 'none'}; failures per trial "
              f"{fit['failures']['per_trial'] or 'none'}")
    print(f"speed-up {fits[1]['wall_time_s'] / fits[workers]['wall_time_s']:.2f}x; same history as serial: "
          f"{fits[1]['history'] == fits[workers]['history']}; load average now {os.getloadavg()[0]:.1f}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-evals", type=int, default=None, help="Nelder-Mead evaluations per fit (60; --speed: 40)")
    ap.add_argument("--write", action="store_true", help=f"store the fit in {CALIBRATED_PRESET.name}")
    ap.add_argument("--speed", type=int, metavar="N", help="time one fit on N recordings, serial and parallel")
    ap.add_argument("--workers", type=int, default=2, help="processes per fit (--speed: of the parallel one)")
    ap.add_argument("--body", default="scaled", choices=("scaled", "recording"),
                    help="every task's body: scaled from stature and mass, or the recording's segment lengths")
    ap.add_argument("--free", default=",".join(FREE), help=f"comma-separated log10-weights to fit (default {','.join(FREE)}; "
                    "dynamic effort is held at 1)")
    args = ap.parse_args()
    free = tuple(args.free.split(","))
    meas = {k: from_json(p.read_text()) for k, p in TRIALS.items()}
    trials = [Trial.from_measurement(k, m, body=args.body) for k, m in meas.items()]
    if args.speed:
        speed(trials, args.speed, args.max_evals or 40, args.workers)
        return
    args.max_evals = args.max_evals or 60

    t0 = time.perf_counter()
    full = calibrate(trials, free=free, max_evals=args.max_evals, workers=args.workers)
    wall = time.perf_counter() - t0
    print(f"calibration on {len(trials)} trials, {len(full['log10_weights'])} free weights: wall {wall:.1f} s "
          f"(goal <= 120 s), {full['evaluations']} loss evaluations, {full['inner_solves']} inner solves "
          f"({full['cold_inner_solves']} cold), loss (RMSE + {END_POSTURE_WEIGHT:g} x placement error) {full['start_loss_deg']:.2f} -> {full['loss_deg']:.2f} deg")
    print("  weights: " + ", ".join(f"{k} {v:.4g}" for k, v in full["weights"].items()))
    folds = leave_one_out(trials, free=free, max_evals=args.max_evals, workers=args.workers)
    for f in folds:
        print(f"  fold without {f['held_out']}: weights "
              + ", ".join(f"{k} {v:.4g}" for k, v in f["fit"]["weights"].items())
              + f"; in-sample {f['fit']['loss_deg']:.2f} deg, {f['fit']['wall_time_s']:.0f} s")

    problems = {"seed": {"preset": "seed"}, "default": {}, "dynamic_effort": {"objective": "dynamic_effort"},
                "calibrated in-sample": {"objective": {"weights": full["weights"]}}}
    print("\nRMSE, degrees (time-normalised lift phase; solve_task cold + compare_lift)")
    print(f"{'trial':<7} {'objective':<20}" + "".join(f"{s[:7]:>8}" for s in SEGMENTS) + f"{'mean':>7}  |"
          + "".join(f"{j[:6]:>7}" for j in JOINTS) + f"{'mean':>7}")
    table = {}
    for stem, m in meas.items():
        ph = lift_phase(m)
        held = next(f for f in folds if stem in f["held_out"])
        runs = {**problems, "calibrated held-out": {"objective": {"weights": held["fit"]["weights"]}}}
        for label, over in runs.items():
            res = solve_task(extract_task(m, ph, body=args.body, **over))
            c = compare_lift(res, m, ph, with_verdicts=False)
            table.setdefault(label, {})[stem] = _summary(c)
            _row(stem, label, c, "" if res["solver"]["success"] else res["solver"]["status"])
    print("\nmean over the trials, segment-angle RMSE: "
          + ", ".join(f"{k} {np.mean([v['mean_segment_rmse_deg'] for v in t.values()]):.2f}" for k, t in table.items()))
    print("end knee / hip error (predicted - recorded), per trial:")
    for k, t in table.items():
        print(f"  {k:<20}" + "  ".join(f"{stem} {v['end_error_deg']['knee']:+.1f}/{v['end_error_deg']['hip']:+.1f}"
                                        for stem, v in t.items()))
    print("per segment, mean over the trials:")
    for k, t in table.items():
        print(f"  {k:<20}" + "".join(f"{s} {np.mean([v['segment_rmse_deg'][s] for v in t.values()]):5.1f}  "
                                       for s in SEGMENTS))
    if args.write:
        preset = {
            "name": "calibrated", "basis": ["dynamic_effort", *free],
            "weights": full["weights"], "log10_weights": full["log10_weights"], "fixed": full["fixed"],
            "fitted_on": {"trials": full["fitted_on"], "source": SOURCE,
                          "body": args.body,
                          "task": f"extract_task of each trial (body {args.body!r}): default preset, objective "
                                  "weights as above"},
            "fit": {"mean_segment_rmse_deg": float(np.mean([v["mean_segment_rmse_deg"]
                                                            for v in table["calibrated in-sample"].values()])),
                    "per_trial": table["calibrated in-sample"], "loss_during_fit_deg": full["loss_deg"],
                    "start_loss_deg": full["start_loss_deg"]},
            "cross_validation": {
                "scheme": folds[0]["scheme"],
                "folds": [{"held_out": f["held_out"][0] if len(f["held_out"]) == 1 else f["held_out"],
                           "weights": f["fit"]["weights"],
                           "in_sample_loss_deg": f["fit"]["loss_deg"],
                           "held_out_errors": table["calibrated held-out"][f["held_out"][0]]}
                          for f in folds],
                "mean_held_out_segment_rmse_deg": float(np.mean([v["mean_segment_rmse_deg"]
                                                                 for v in table["calibrated held-out"].values()]))},
            "comparison": {k: table[k] for k in ("seed", "default", "dynamic_effort")},
            "optimiser": {**full["optimiser"], "evaluations": full["evaluations"], "inner_solves": full["inner_solves"],
                          "wall_time_s": wall},
            "made_by": "bench/bench_calibrate.py --write",
        }
        CALIBRATED_PRESET.write_text(json.dumps(preset, indent=1) + "\n")
        print(f"\nwritten: {CALIBRATED_PRESET}")


if __name__ == "__main__":
    import figures

    speed = "--speed" in sys.argv
    with figures.tee(figures.FIGURES / ("calibrate_speed.md" if speed else "calibrate_fit.md"),
                     "Calibration speed on more recordings" if speed else "Calibration on the Millard stoops, with its folds",
                     "One fit timed serial and on processes, the same history in both (docs/benchmarks.md)." if speed else
                     "The fit on all three Millard stoops, each trial left out in turn, and every trial re-solved under the "
                     "seed preset, the default, dynamic effort, the fit in-sample and the folds held out "
                     "(docs/objective-fit.md, \"Calibration\")."):
        main()
