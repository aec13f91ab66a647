"""Choosing the default objective's weights on evidence, with the choice judged held out
(docs/measurements.md, "Choosing the default").

    .venv/bin/python bench/study_default_fit.py [--workers 2]

A grid of weightings of the default's terms (problem/objectives.py: dynamic effort held at 1;
placement posture, joint limits, joint acceleration varied) is solved on
- the two workplace lifts of tests/solve/test_human_posture.py (the seed lift and a floor-to-bench
  lift), with that test's five posture checks: a weighting that fails any of them (or fails to
  solve) is not admissible, whatever it scores on the recordings;
- the three Millard 2017 stoops (bench/data/millard2017) on the recording's body
  (`"body": "recording"`, measure/task.py): mean segment-angle RMSE, end knee and hip errors.

Then leave one trial out: for each Millard trial, the admissible weighting with the lowest loss
on the other two (the calibration's: mean RMSE plus half the RMS segment error at placement) is
chosen and scored on the held-out one, which took no part in the
choice. Prints the grid, each fold's choice and its held-out figures, and the weighting chosen
on all three trials (the candidate for the default; in-sample there, so its held-out figure is
the folds').
"""

from __future__ import annotations

import argparse
import itertools
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))
sys.path.insert(0, str(HERE))

from liftsim.calibrate.search import loss_of  # noqa: E402
from liftsim.measure import from_json  # noqa: E402
from liftsim.measure.compare import compare_lift  # noqa: E402
from liftsim.measure.task import extract_task, lift_phase  # noqa: E402
from liftsim.problem.errors import SolveFailed  # noqa: E402
from liftsim.solve import solve_task  # noqa: E402
from solve.test_human_posture import LIFTS  # noqa: E402
from study_objective import posture_checks  # noqa: E402

MILLARD = {f"stoop{n}": HERE / "data" / "millard2017" / f"stoop{n}.json" for n in (1, 2, 3)}
PLACEMENT = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)
LIMITS = (0.1, 0.3, 1.0)
ACCEL = (1e-4, 3e-4, 6e-4, 1e-3, 2e-3)


def posture_failures(r: dict) -> list[str]:
    """The checks of tests/solve/test_human_posture.py that `r` fails, on the numbers
    bench/study_objective.py reads off a result (surfaces: the solve holds them)."""
    c = posture_checks(r)
    out = []
    if c["knee0"] < 20.0 or c["hip0"] > r["model"]["joint_ranges_deg"]["hip"][1] - 5.0:
        out.append(f"lift-off stoop (knee {c['knee0']:.0f}, hip {c['hip0']:.0f})")
    if c["knee1"] > 30.0 or c["hip1"] > 70.0:
        out.append(f"placement knee {c['knee1']:.0f}, hip {c['hip1']:.0f}")
    if c["rebend"] > 10.0:
        out.append("knee re-bends")
    if not c["half"] >= 0.5:  # nan: the knee does not extend
        out.append("knee extension late")
    return out


def evaluate(weights: dict) -> dict:
    objective = {"weights": weights}
    fails = []
    for name, task in LIFTS.items():
        try:
            fails += [f"{name}: {f}" for f in posture_failures(solve_task({**task, "objective": objective}))]
        except SolveFailed as e:
            fails.append(f"{name}: solve failed ({str(e)[:60]})")
    millard = {}
    for stem, path in MILLARD.items():
        m = from_json(path.read_text())
        ph = lift_phase(m)
        try:
            c = compare_lift(solve_task(extract_task(m, ph, body="recording", objective=objective)), m, ph,
                             with_verdicts=False)
        except SolveFailed:
            millard[stem] = None
            continue
        jt, seg = c["joint_angles"]["per_angle"], c["segment_angles"]["per_angle"]
        millard[stem] = {"rmse": c["segment_angles"]["mean_rmse_deg"], "end_knee": jt["knee"]["end_error"],
                         "end_hip": jt["hip"]["end_error"],
                         "end_rms": float(np.sqrt(np.mean([v["end_error"] ** 2 for v in seg.values()])))}
    return {"weights": weights, "posture_failures": fails, "millard": millard}


def _mean(row: dict, stems) -> float:
    vals = [row["millard"][s] for s in stems]
    return float("inf") if any(v is None for v in vals) else float(np.mean([v["rmse"] for v in vals]))


def _loss(row: dict, stems) -> float:
    """The calibration's loss (calibrate/search.py loss_of: RMSE plus END_POSTURE_WEIGHT × the RMS
    segment error at placement, averaged over the trials); a failed solve makes it infinite."""
    vals = [row["millard"][s] for s in stems]
    if any(v is None for v in vals):
        return float("inf")
    return loss_of({s: {"failed": False, "mean_deg": v["rmse"], "end_deg": v["end_rms"]} for s, v in zip(stems, vals)})


def _label(w: dict) -> str:
    return f"placement {w['placement_posture']:g}, limits {w['joint_limits']:g}, accel {w['joint_acceleration']:g}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    grid = [{"dynamic_effort": 1.0, "placement_posture": p, "joint_limits": lim, "joint_acceleration": acc}
            for p, lim, acc in itertools.product(PLACEMENT, LIMITS, ACCEL)]
    with ProcessPoolExecutor(args.workers) as ex:
        rows = list(ex.map(evaluate, grid))
    stems = list(MILLARD)
    print("grid (Millard on the recording body: mean segment RMSE per trial; admissible = passes the posture checks)")
    for r in rows:
        per = ", ".join("failed" if r["millard"][s] is None else f"{r['millard'][s]['rmse']:.1f}" for s in stems)
        print(f"  {_label(r['weights']):<45} Millard {_mean(r, stems):5.2f}° ({per})  "
              + ("admissible" if not r["posture_failures"] else "NOT admissible: " + "; ".join(r["posture_failures"])))
    ok = [r for r in rows if not r["posture_failures"]]
    if not ok:
        print("no admissible weighting")
        return
    print("\nleave one trial out: chosen on the other two, scored on the held-out one")
    held = []
    for s in stems:
        train = [x for x in stems if x != s]
        best = min(ok, key=lambda r: _loss(r, train))
        h = best["millard"][s]
        held.append(h)
        print(f"  held out {s}: chose {_label(best['weights'])} (in-sample {_mean(best, train):.2f}°); held-out "
              + ("failed" if h is None else f"{h['rmse']:.2f}°, end knee {h['end_knee']:+.1f}°, end hip {h['end_hip']:+.1f}°"))
    if all(h is not None for h in held):
        print(f"  mean held-out {np.mean([h['rmse'] for h in held]):.2f}°; worst end knee "
              f"{max(abs(h['end_knee']) for h in held):.1f}°, worst end hip {max(abs(h['end_hip']) for h in held):.1f}°")
    best = min(ok, key=lambda r: _loss(r, stems))
    print(f"\nchosen on all three trials: {_label(best['weights'])}; in-sample {_mean(best, stems):.2f}° "
          + "; ".join(f"{s} end knee {best['millard'][s]['end_knee']:+.1f}°, hip {best['millard'][s]['end_hip']:+.1f}°"
                      for s in stems))


if __name__ == "__main__":
    import figures

    with figures.tee(figures.FIGURES / "default_fit.md", "Choosing the default objective's weights, judged held out",
                     "The grid of weightings of the default's terms on the two workplace lifts of "
                     "tests/solve/test_human_posture.py (admissible: every posture check passes) and the three Millard stoops "
                     "(comparison body), then leave one trial out among the admissible ones (docs/objective-fit.md, "
                     "\"Defaults from evidence\")."):
        main()
