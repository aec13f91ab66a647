"""OpenBLAS threads under Ipopt's MUMPS (liftsim.settings `blas_threads`): CPU and wall time of
the same solves in a whole process with one thread (the default) and with one per core, in turn.

    .venv/bin/python bench/bench_blas_threads.py [--runs 5] [--threads 2]
        [--out docs/figures/blas_threads.md]

Each run is a fresh process (OpenBLAS reads its thread count once, when CasADi loads the Ipopt
plugin) that solves three floor-to-bench variants of bench/bench_variants.py (12 kg / 55 cm /
1.2 s, 12 kg / 65 cm / 1.5 s, 16 kg / 55 cm / 1.5 s) and the seed lift, with OPENBLAS_NUM_THREADS
set to 1 or to `--threads`, the two alternating; CPU is the child's user + system time (its
rusage), wall its elapsed time. Medians of `runs` each and the ratio of the medians; the motions
of the two agree to rounding (printed: the largest design-vector difference).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import figures  # noqa: E402

CHILD = """
import json, sys
sys.path.insert(0, {bench!r})
from bench_variants import variant
from liftsim.problem.task import SEED_TASK
from liftsim.solve import solve_task
xs = [solve_task(variant(m, o, d))["solver"]["x_opt"] for m, o, d in ((12, .55, 1.2), (12, .65, 1.5), (16, .55, 1.5))]
xs.append(solve_task(SEED_TASK)["solver"]["x_opt"])
print(json.dumps(xs))
"""


def one(threads: int) -> tuple[float, float, list]:
    """(CPU s, wall s, design vectors) of one child process with `threads` OpenBLAS threads."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS=str(threads))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", CHILD.format(bench=str(Path(__file__).resolve().parent))],
                         env=env, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall, json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--out", default="docs/figures/blas_threads.md")
    a = ap.parse_args(argv)
    counts = (1, a.threads)
    got: dict[int, list] = {n: [] for n in counts}
    one(1)  # warm-up: the compiled libraries and the file cache
    for _ in range(a.runs):
        for n in counts:
            got[n].append(one(n))
    med = {n: (statistics.median(c for c, _, _ in got[n]), statistics.median(w for _, w, _ in got[n])) for n in counts}
    dx = max(abs(u - v) for xa, xb in zip(got[1][0][2], got[a.threads][0][2]) for u, v in zip(xa, xb))
    rows = [[f"{n}", f"{med[n][0]:.2f}", f"{med[n][1]:.2f}"] for n in counts]
    lines = figures.table(["OpenBLAS threads", "CPU s (median)", "wall s (median)"], rows) + [
        "",
        f"{a.threads} threads ÷ 1 thread: CPU {med[a.threads][0] / med[1][0]:.2f}×, "
        f"wall {med[a.threads][1] / med[1][1]:.2f}× ({a.runs} runs each, alternating; {os.cpu_count()} cores).",
        "",
        f"Largest design-vector difference between the two: {dx:.1e}.",
    ]
    print("\n".join(lines))
    figures.write(a.out, "OpenBLAS threads under Ipopt's MUMPS",
                  "Four solves (three floor-to-bench variants and the seed lift) in a fresh process each run, "
                  "with one OpenBLAS thread (LiftSim's default: the setting `blas_threads`, environment variable "
                  "OPENBLAS_NUM_THREADS, docs/settings.md) and with one per core, in turn.", lines)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
