"""Time the calibration on 15 lifts, 40 evaluations (docs/calibration.md, "Speed").

    .venv/bin/python bench/bench_calibrate_15.py [--repeats 3] [--workers 2]

The lifts: bench/calibration_sets.py "larger" (3 Millard stoops, 12 SYNTHETIC lifts of 3
synthetic people; 4 people). Each repeat is `calibrate(trials, max_evals=40, workers=...)` from
cold, as the product owner calls it; prints each wall time, the median and the machine's load
average before and after (a loaded machine is slower). Then, at the fitted weights, how many
of the 15 fitted lifts and of 15 lifts of 3 other (synthetic) people `solve_task` solves, cold,
the full result path, and the other people's mean segment-angle RMSE, fitted against default.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from calibration_sets import larger, others  # noqa: E402
from liftsim.calibrate import calibrate  # noqa: E402
from liftsim.calibrate.inner import trial_error  # noqa: E402
from liftsim.problem.errors import SolveFailed  # noqa: E402
from liftsim.solve import solve_task  # noqa: E402
import figures  # noqa: E402  (bench/, the script's own directory)


def _cpu_s() -> float:
    """CPU seconds of this process and its ended children (the fit's worker processes, joined)."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def solved(trials, weights) -> int:
    n = 0
    for t in trials:
        try:
            n += bool(solve_task({**t.task, "objective": {"weights": weights}})["solver"]["success"])
        except SolveFailed:
            pass
    return n


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--max-evals", type=int, default=40)
    args = ap.parse_args()
    trials = larger()
    print(f"{len(trials)} lifts of {len({t.subject for t in trials})} people, {args.max_evals} evaluations, "
          f"{args.workers} workers, {os.cpu_count()} cores", flush=True)
    walls, cpus, fit = [], [], None
    for r in range(args.repeats):
        load0 = os.getloadavg()[0]
        t0, c0 = time.perf_counter(), _cpu_s()
        fit = calibrate([t.fresh() for t in trials], max_evals=args.max_evals, workers=args.workers)
        walls.append(time.perf_counter() - t0)
        cpus.append(_cpu_s() - c0)
        print(f"  repeat {r + 1}: {walls[-1]:.1f} s wall, {cpus[-1]:.1f} s CPU over all its processes "
              f"({fit['evaluations']} evaluations, {fit['inner_solves']} inner "
              f"solves, {fit['cold_inner_solves']} cold, {fit['walked_predictions']} walked; load average "
              f"{load0:.1f} -> {os.getloadavg()[0]:.1f})", flush=True)
    print(f"median wall time {statistics.median(walls):.1f} s over {len(walls)} repeat(s) (target <= 90 s); median "
          f"CPU time {statistics.median(cpus):.1f} s, i.e. {statistics.median(cpus) / args.workers:.1f} s of wall time "
          f"on {args.workers} cores that nothing else uses")
    w = fit["weights"]
    ho = fit["held_out"]
    print("fitted weights: " + ", ".join(f"{k} {v:.4g}" for k, v in w.items()))
    print(f"held out ({ho['scheme']}, choice among the search's evaluations): calibrated {ho['held_out_deg']:.2f} deg, "
          f"default {ho['default_held_out_deg']:.2f} deg; lambda {ho['lambda_deg']}; {fit['verdict']}")
    print(f"failures at the kept weights: {sorted(fit['failures']['failed_at_best']) or 'none'}; "
          f"walks per trial: {fit['walks']['per_trial'] or 'none'}")
    other = others()
    print(f"solve_task at the fitted weights: {solved(trials, w)}/{len(trials)} fitted lifts, "
          f"{solved(other, w)}/{len(other)} lifts of 3 other people")
    errs = {k: [trial_error(t.fresh(), ws) for t in other] for k, ws in (("fitted", w), ("default",
                                                                                        fit["default_weights"]))}
    print("other people, mean segment RMSE: " + ", ".join(
        f"{k} {np.mean([e['mean_deg'] for e in v if not e['failed']]):.2f} deg "
        f"({sum(not e['failed'] for e in v)}/{len(v)} solved)" for k, v in errs.items()))


if __name__ == "__main__":
    figures.run(main, "calibrate_15", "Calibration on 15 lifts",
                         "40 evaluations, serial and in parallel (docs/benchmarks.md, docs/calibration.md).")
