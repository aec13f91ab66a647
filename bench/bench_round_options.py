"""The limit-check rounds (liftsim.refine) of the 27 floor-to-bench variants under other settings
than today's, beside today's in one process: iterations, objective and motion.

    .venv/bin/python bench/bench_round_options.py [--out docs/figures/round_options.md]

Settings tried (each against "today"): "residual checked", the paper transcription's solvers
without fast_step_computation (transcription/paper.py FAST_STEP), so that Ipopt checks the
residual of each linear solve, as before; "filter held", the rounds' line search without
accept_after_max_steps (transcription/paper.py SLOT_WARM_START_OPTIONS), as the rounds were
before it; "fill", a violated stretch also gets check times inside
it, at most T/18 apart, besides its peaks and ends (fewer rounds, more slots in the first);
"barrier 1e-2", the rounds' warm start with μ₀ and pushes 10⁻² instead of 10⁻⁴ (fewer iterations
per round). A round's slots and barrier decide which local solution the rounds end in, so the
motions move: the table counts the variants whose objective is lower / higher than today's
(by more than 1e-4) and those whose joint angles move by more than 2°, and the median and
slowest Ipopt solve time (the settings run one after another in the same process, so compare
them on a quiet machine). Today's settings are kept in liftsim; this is the evidence for them.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import figures  # noqa: E402
from bench_variants import DURATIONS_S, MASSES_KG, OUT_M, max_angle_diff_deg, run_one, variant  # noqa: E402

from liftsim import refine, solve  # noqa: E402
from liftsim.transcription import paper  # noqa: E402

FILL_PER_DURATION = 18


def _fill_times(viol, have, room):
    """refine.new_check_times, then points inside each violated stretch at most T/18 apart."""
    out = _TODAY_NEW_TIMES(viol, have, room)
    s, t = viol["score"], viol["t"]
    h, bad, n, k = (t[-1] - t[0]) / FILL_PER_DURATION, s > 0, len(s), 0
    fill = []
    while k < n:
        if not bad[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and bad[j + 1]:
            j += 1
        m = int(np.ceil((t[j] - t[k]) / h))
        fill += [int(np.argmin(np.abs(t - (t[k] + (t[j] - t[k]) * i / m)))) for i in range(1, m)]
        k = j + 1
    for k in sorted(fill, key=lambda k: -s[k]):
        if len(out) >= room:
            break
        if all(abs(t[k] - x) > 1e-9 for x in have + out):
            out.append(float(t[k]))
    return out


_TODAY_NEW_TIMES = refine.new_check_times


@contextlib.contextmanager
def setting(name: str):
    saved, saved_retry = dict(paper.SLOT_WARM_START_OPTIONS), dict(paper.SLOT_RETRY_OPTIONS)
    saved_node = dict(paper.NODE_ONLY_OPTIONS)
    if name == "residual checked":
        for opts in (paper.NODE_ONLY_OPTIONS, paper.SLOT_WARM_START_OPTIONS, paper.SLOT_RETRY_OPTIONS):
            opts.pop("ipopt.fast_step_computation")
    elif name == "filter held":
        for opts in (paper.SLOT_WARM_START_OPTIONS, paper.SLOT_RETRY_OPTIONS):
            opts.pop("ipopt.accept_after_max_steps")
    elif name == "fill":
        refine.new_check_times = _fill_times
    elif name == "barrier 1e-2":
        paper.SLOT_WARM_START_OPTIONS.update({k: 1e-2 for k in ("ipopt.mu_init", "ipopt.warm_start_bound_push",
                                                                "ipopt.warm_start_mult_bound_push",
                                                                "ipopt.warm_start_slack_bound_push")})
    solve._CACHE.clear()  # every solver rebuilt with these options
    try:
        yield
    finally:
        refine.new_check_times = _TODAY_NEW_TIMES
        for opts, kept in ((paper.SLOT_WARM_START_OPTIONS, saved), (paper.SLOT_RETRY_OPTIONS, saved_retry),
                           (paper.NODE_ONLY_OPTIONS, saved_node)):
            opts.clear()
            opts.update(kept)
        solve._CACHE.clear()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/figures/round_options.md")
    a = ap.parse_args(argv)
    names = ["today", "residual checked", "filter held", "fill", "barrier 1e-2"]
    rows = {n: [] for n in names}
    for n in names:
        with setting(n):
            run_one(variant(8.0, 0.55, 2.0))  # builds the slot solvers outside the figures
            for m, x, d in itertools.product(MASSES_KG, OUT_M, DURATIONS_S):
                rows[n].append(run_one(variant(m, x, d)))
            print(n, "done", flush=True)
    lines = []
    head = ["setting", "solved", "solve s: median", "slowest", "iterations: median", "most", "total",
            "rounds: total iterations",
            "motions moved > 2°", "objective lower / higher than today's", "largest rise of an objective"]
    table = []
    for n in names:
        s = [r for r in rows[n] if r["outcome"] == "solved"]
        it = [r["iterations"] for r in s]
        moved = sum(max_angle_diff_deg(r, t) > 2.0 for r, t in zip(rows[n], rows["today"]))
        df = [r["objective"] / t["objective"] - 1 for r, t in zip(rows[n], rows["today"])]
        ts = [r["solve_time_s"] for r in s]
        table.append([n, f"{len(s)}/27", f"{np.median(ts):.3f}", f"{max(ts):.2f}", f"{np.median(it):.0f}", max(it), sum(it),
                      sum(r["where"]["rounds"] for r in rows[n])]
                     + ([moved, f"{sum(d < -1e-5 for d in df)} / {sum(d > 1e-5 for d in df)}",
                         f"{100 * max(df):+.1f} %"] if n != "today" else ["—", "—", "—"]))
    lines += figures.table(head, table)
    about = ("Iterations are exact; the motions of the other settings are compared with today's on the same "
             "variant (largest joint-angle difference over the lift).")
    figures.write(a.out, "Limit-check rounds under other settings", about, lines)
    for r in table:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
