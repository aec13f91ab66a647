"""MUMPS's fill-reducing ordering on the paper transcription's solvers: CPU per Ipopt iteration
and iterations of the same solves, the node-only NLP and its 16-slot re-solves (liftsim.refine).

    .venv/bin/python bench/bench_orderings.py [--reps 7] [--out docs/figures/mumps_orderings.md]

The solves are those of the 16 kg / 55 cm / 1.5 s floor-to-bench variant (bench/bench_variants.py):
its node-only solve and its first two rounds on the 16-slot solver, each re-run from the same
start (x0, multipliers, bounds, parameters) with every ordering, interleaved, `reps` times; CPU
per iteration is the least over the repetitions (time.process_time around the solver call).
Slot rows couple all 25 control points, which is what the orderings handle differently.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import figures  # noqa: E402
from bench_variants import variant  # noqa: E402

from liftsim import solve  # noqa: E402
from liftsim.transcription import common, paper  # noqa: E402

ORDERINGS = {"automatic (7)": 7, "AMD (0)": 0, "AMF (2)": 2, "SCOTCH (3)": 3, "PORD (4)": 4, "METIS (5)": 5,
             "QAMD (6)": 6}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--out", default="docs/figures/mumps_orderings.md")
    a = ap.parse_args(argv)
    captured = []
    run = solve._run

    def capture(built, x0, P, bounds, progress, **warm):
        captured.append((built.n_slots, x0, P, bounds, warm))
        return run(built, x0, P, bounds, progress, **warm)

    solve._run = capture
    try:
        solve.solve_task(variant(16.0, 0.55, 1.5))
    finally:
        solve._run = run
    calls = [c for c in captured if c[0] in (0, 16)][:3]
    saved, saved_slot = dict(common.IPOPT_OPTIONS), dict(paper.SLOT_WARM_START_OPTIONS)
    solvers = {}
    try:
        for name, order in ORDERINGS.items():
            common.IPOPT_OPTIONS["ipopt.mumps_pivot_order"] = order
            paper.SLOT_WARM_START_OPTIONS["ipopt.mumps_pivot_order"] = order
            solve._CACHE.clear()
            solvers[name] = {n: solve.get_solver("paper/10/weighted" + (f"/slots/{n}" if n else ""))[0] for n in (0, 16)}
    finally:
        common.IPOPT_OPTIONS.clear(), common.IPOPT_OPTIONS.update(saved)
        paper.SLOT_WARM_START_OPTIONS.clear(), paper.SLOT_WARM_START_OPTIONS.update(saved_slot)
        solve._CACHE.clear()
    cpu = {(name, k): [] for name in ORDERINGS for k in range(len(calls))}
    out = {}
    for _ in range(a.reps):
        for name in ORDERINGS:
            for k, (n, x0, P, (lbx, ubx, lbg, ubg), warm) in enumerate(calls):
                s = solvers[name][n].solver
                c0 = time.process_time()
                sol = s(x0=x0, p=P, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, **warm)
                cpu[(name, k)].append(time.process_time() - c0)
                out[(name, k)] = (int(s.stats()["iter_count"]), float(sol["f"]))
    labels = [("node-only" if n == 0 else f"{n}-slot round {k}") for k, (n, *_) in enumerate(calls)]
    rows = [[name] + [f"{out[(name, k)][0]} it, {1000 * min(cpu[(name, k)]) / max(out[(name, k)][0], 1):.2f} ms/it"
                      for k in range(len(calls))] for name in ORDERINGS]
    about = ("The same three solves with each MUMPS ordering (Ipopt `mumps_pivot_order`); iterations and the "
             "least CPU ms per iteration over the repetitions. Other jobs on the machine inflate CPU too: compare "
             "the rows of one run.")
    figures.write(a.out, "MUMPS orderings on the paper transcription's solvers", about,
                  figures.table(["ordering"] + labels, rows))
    for r in rows:
        print(" | ".join(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
