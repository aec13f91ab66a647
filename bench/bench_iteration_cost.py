"""What one Ipopt iteration costs on each solver the 27 floor-to-bench variants use: the node-only
NLP, each check-slot solver (liftsim.refine) and the collocation fallback grids.

    .venv/bin/python bench/bench_iteration_cost.py [--out docs/figures/iteration_cost.md]

The variants of bench/bench_variants.py are solved once each, in one process, after one warm-up
solve. Every Ipopt call (liftsim.solve._run) is recorded with its solver, constraint rows,
iterations, wall time and the time CasADi reports for the NLP's function evaluations (f, g and
their derivatives: `t_proc_nlp_*` of the solver's stats). Per solver the table gives the calls,
the iterations, the median milliseconds per iteration over its calls, the share of its time in
function evaluations (the rest is Ipopt itself, MUMPS's factorisations chiefly), and the share of
all Ipopt time. A least-squares line through the paper solvers' median cost per iteration against
their rows says what one more constraint row costs each iteration: an unused check slot's rows
are rows too (constraints with two infinite bounds stay in Ipopt's linear system).
"""

from __future__ import annotations

import argparse
import collections
import itertools
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import figures  # noqa: E402
from bench_variants import DURATIONS_S, MASSES_KG, OUT_M, run_one, variant  # noqa: E402

from liftsim import solve  # noqa: E402

FUNCTION_STATS = ("t_proc_nlp_f", "t_proc_nlp_g", "t_proc_nlp_grad_f", "t_proc_nlp_jac_g", "t_proc_nlp_hess_l")


def _label(built) -> str:
    if built.kind == "paper":
        n = getattr(built, "n_slots", 0)
        return f"paper, {n} check slots" if n else "paper, node-only"
    return f"{built.kind}, {built.n_nodes} nodes"


def record(calls: list[dict]):
    """Wrap liftsim.solve._run so that every Ipopt call is appended to `calls`."""
    inner = solve._run

    def run(built, *args, **kwargs):
        sol, stats, dt = inner(built, *args, **kwargs)
        calls.append({"solver": _label(built), "ng": built.ng, "nx": built.nx, "iterations": int(stats["iter_count"]),
                      "wall_s": dt, "functions_s": sum(float(stats.get(k, 0.0)) for k in FUNCTION_STATS)})
        return sol, stats, dt
    solve._run = run
    return inner


def table(calls: list[dict]) -> tuple[list[list[object]], tuple[float, float] | None]:
    by = collections.defaultdict(list)
    for c in calls:
        by[(c["solver"], c["ng"])].append(c)
    total = sum(c["wall_s"] for c in calls)
    rows, fit = [], []
    order = sorted(by, key=lambda k: (not k[0].startswith("paper"), k[1]))
    for solver, ng in order:
        cs = [c for c in by[(solver, ng)] if c["iterations"] > 0]
        if not cs:
            continue
        per_it = statistics.median(1000 * c["wall_s"] / c["iterations"] for c in cs)
        wall, fun = sum(c["wall_s"] for c in cs), sum(c["functions_s"] for c in cs)
        rows.append([solver, ng, len(cs), sum(c["iterations"] for c in cs), f"{per_it:.2f}",
                     f"{100 * fun / wall:.0f} %", f"{100 * wall / total:.0f} %"])
        if solver.startswith("paper"):
            fit.append((ng, per_it))
    line = None
    if len(fit) >= 3:
        slope, icpt = np.polyfit([f[0] for f in fit], [f[1] for f in fit], 1)
        line = (1000 * float(slope), float(icpt))
    return rows, line


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None, help="write the table as Markdown (docs/figures/iteration_cost.md)")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    run_one(variant(8.0, 0.55, 1.5))  # builds the solvers the variants use first; not counted
    calls: list[dict] = []
    inner = record(calls)
    try:
        outcomes = [run_one(variant(m, o, d))["outcome"] for m, o, d in itertools.product(MASSES_KG, OUT_M, DURATIONS_S)]
    finally:
        solve._run = inner
    rows, line = table(calls)
    head = ["solver", "constraint rows", "Ipopt calls", "iterations", "ms per iteration (median)",
            "in function evaluations", "share of all Ipopt time"]
    lines = figures.table(head, rows)
    solved = sum(o == "solved" for o in outcomes)
    lines += ["", f"{solved} of {len(outcomes)} variants solved; {sum(c['iterations'] for c in calls)} iterations, "
              f"{sum(c['wall_s'] for c in calls):.2f} s of Ipopt time in all."]
    if line is not None:
        lines += ["", f"Paper solvers, median ms per iteration against constraint rows (least squares): "
                  f"{line[0]:.1f} µs per row per iteration, {line[1]:.2f} ms at no rows."]
    print("\n".join(lines))
    if args.out:
        figures.write(args.out, "What an Ipopt iteration costs, per solver",
                      "The 27 floor-to-bench variants of bench/bench_variants.py, one process, each solved once "
                      "after one warm-up solve. Wall time per Ipopt call (liftsim.solve._run); function "
                      "evaluations as CasADi's solver stats count them. The machine may be shared: compare "
                      "the rows of one run.", lines, time.perf_counter() - t0)
    return 0


if __name__ == "__main__":
    sys.exit(main())
