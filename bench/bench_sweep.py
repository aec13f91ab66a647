"""Sweep bench: wall time and solver builds of a 3×3 sweep (API + real workers) and a 10×10
local sweep (one process). Prints medians of repeated runs; no assertions (tests do those).

    .venv/bin/python bench/bench_sweep.py [--repeat N] [--skip-api] [--skip-local]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

from liftsim.problem.task import SEED_TASK  # noqa: E402
import figures  # noqa: E402  (bench/, the script's own directory)

GRID_3x3 = {"box.mass": [5, 10, 15], "end.y": [1.0, 1.2, 1.4]}
GRID_10x10 = {"box.mass": [2.0 + 1.5 * i for i in range(10)], "end.y": [1.0 + 0.05 * i for i in range(10)]}


def bench_local(grid: dict, warm: bool = True) -> dict:
    """A local sweep in a fresh child process (so the first point pays the build); `warm`:
    each point warm-started from its serpentine neighbour's result (run_local's default)."""
    import subprocess

    code = ("import json,sys; from liftsim.sweep.local import run_local; from liftsim.problem.task import SEED_TASK;"
            f"out=run_local({{'base_task': SEED_TASK, 'grid': {json.dumps(grid)}}}, warm_start={warm});"
            "ok=sum(r['status']=='succeeded' for r in out['rows']);"
            "it=out['iterations'];"
            "print(json.dumps({'n_points': out['n_points'], 'wall_time_s': out['wall_time_s'], 'n_builds': out['n_builds'],"
            "'succeeded': ok, 'warm_start': out['warm_start'], 'n_warm_started': out['n_warm_started'],"
            "'n_cold_retries': out['n_cold_retries'], 'iterations_total': it['warm_started']['total'] + it['cold']['total'],"
            "'iterations_median_warm': it['warm_started']['median'], 'iterations_median_cold': it['cold']['median']}))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=REPO)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def bench_api(grid: dict, n_workers: int = 2) -> dict:
    from _live import live_service

    spec = {"base_task": SEED_TASK, "grid": grid}
    with live_service(n_workers=n_workers) as svc, svc.client() as c:
        t0 = time.perf_counter()
        sweep_id = c.post("/api/v1/sweeps", json=spec).raise_for_status().json()["id"]
        while True:
            s = c.get(f"/api/v1/sweeps/{sweep_id}").raise_for_status().json()
            if s["status"] == "finished":
                break
            time.sleep(0.1)
        wall = time.perf_counter() - t0
        builds = sum(0 if c.get(f"/api/v1/jobs/{r['job_id']}/result").json()["solver"].get("solver_reused") else 1
                     for r in s["rows"] if r["status"] == "succeeded")
    # each worker's solver child also builds the seed structure once at start-up (warm-up), so the
    # total is n_workers + the builds jobs paid for
    return {"n_points": s["n_points"], "wall_time_s": wall, "n_builds": builds + n_workers, "job_builds": builds,
            "workers": n_workers, "succeeded": s["counts"]["succeeded"]}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--skip-api", action="store_true")
    ap.add_argument("--skip-local", action="store_true")
    args = ap.parse_args()
    cases = []
    if not args.skip_api:
        cases.append(("3x3 via API, 2 workers", lambda: bench_api(GRID_3x3)))
    if not args.skip_local:
        cases.append(("3x3 local", lambda: bench_local(GRID_3x3)))
        cases.append(("10x10 local", lambda: bench_local(GRID_10x10)))
        cases.append(("10x10 local, cold (no warm start)", lambda: bench_local(GRID_10x10, warm=False)))
    for name, fn in cases:
        runs = [fn() for _ in range(args.repeat)]
        med = statistics.median(r["wall_time_s"] for r in runs)
        last = runs[-1]
        print(f"{name}: median wall {med:.2f} s over {args.repeat} runs; {last['n_points']} points, "
              f"{last['succeeded']} succeeded, solver builds {[r['n_builds'] for r in runs]}"
              + (f" (= {last['workers']} worker warm-up builds + {last['job_builds']} paid by jobs)" if "job_builds" in last else "")
              + (f", warm start: {last['warm_start']} ({last['n_warm_started']} points warm-started, "
                 f"{last['n_cold_retries']} cold retries; iterations total {last['iterations_total']}, median "
                 f"warm {last['iterations_median_warm']} / cold {last['iterations_median_cold']})"
                 if "warm_start" in last else ""))
    return 0


if __name__ == "__main__":
    sys.exit(figures.run(main, "sweep", "Sweeps: wall time and solver builds",
                         "A 3 × 3 sweep through the API and a 10 × 10 local sweep (docs/benchmarks.md)."))
