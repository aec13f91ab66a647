"""Where node-only limit checks break limits between the time sequences, and what the default's
adaptive checks and 27 fixed checks give instead (docs/transcriptions.md, "Limits between the
time sequences"): the two lifts of tests/solve/test_adaptive_limits.py (the seed lift with a
32 kg box on the default settings, where a torque breaks its limit; the seed preset with a 25 kg
box, where the box enters the shank), each with limit_checks "nodes", "dense" and "adaptive".

    .venv/bin/python bench/limits_between.py [--out docs/figures/limits_between.md]

Per case: iterations, constraint-generation rounds, objective, the largest torque over its limit
on the dense samples per joint (solver.peak_dense_torque_over_limit), the smallest exact
body–box clearance on the dense samples, and what tests/_constraint_check.check_dense_limits
finds broken. What the modes cost on the random suite: bench/bench_limits.py.
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))
sys.path.insert(0, str(HERE.parent / "tests" / "solve"))

import figures  # noqa: E402
from _constraint_check import check_dense_limits  # noqa: E402
from liftsim.problem.errors import SolveFailed  # noqa: E402
from test_adaptive_limits import COLLIDING, HEAVY  # noqa: E402

from liftsim.solve import solve_task  # noqa: E402

JOINTS = ("ankle", "knee", "hip", "shoulder", "elbow")


def row(name: str, task: dict, checks: str) -> list[object]:
    t = dict(copy.deepcopy(task), transcription={"kind": "paper", "limit_checks": checks})
    try:
        r = solve_task(t)
    except SolveFailed as e:
        return [name, checks, f"not solved: {str(e)[:80]}…", "", "", "", "", ""]
    s = r["solver"]
    rounds = len((s.get("refinement") or {}).get("rounds") or [])
    peak = ", ".join(f"{s['peak_dense_torque_over_limit'][j]:.3f}" for j in JOINTS)
    clear = (f"{100 * s['min_dense_clearance_m']:+.2f} cm ({s['min_dense_clearance_segment']}, "
             f"t = {s['min_dense_clearance_t_s']:.2f} s)")
    broken = "; ".join(check_dense_limits(r)) or "none"
    return [name, checks, s["iterations"], rounds, f"{s['objective']:.4f}", peak, clear, broken[:160]]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=Path, default=figures.FIGURES / "limits_between.md")
    args = ap.parse_args()
    t0 = time.perf_counter()
    rows = []
    for name, task in (("default settings, 32 kg box", HEAVY), ("seed preset, 25 kg box", COLLIDING)):
        for checks in ("nodes", "dense", "adaptive"):
            rows.append(row(name, task, checks))
            print(rows[-1], flush=True)
    lines = figures.table(["seed lift", "limit_checks", "iterations", "rounds", "objective",
                           "peak dense τ/limit: ankle, knee, hip, shoulder, elbow", "min dense clearance",
                           "broken on the dense samples"], rows)
    figures.write(args.out, "Limits between the time sequences",
                  "The two lifts of tests/solve/test_adaptive_limits.py with node-only, 27 fixed and adaptive "
                  "limit checks (docs/transcriptions.md).", lines, time.perf_counter() - t0)


if __name__ == "__main__":
    main()
