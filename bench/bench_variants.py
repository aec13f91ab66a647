"""The 27 variants of the floor-to-bench lift, in one process: outcome, iterations, solve time,
where the iterations go, and the seed lift beside them; optionally the rounds before, side by side.

    .venv/bin/python bench/bench_variants.py [--compare] [--seed-runs 5]
        [--out docs/figures/floor_to_bench_variants.md]

The lift of tests/solve/test_human_posture.py (a 1.60 m, 55 kg worker; a 30 × 30 cm box, the
hands 15 cm above the floor and 35 cm out, placed at 100 cm) with 8 / 12 / 16 kg × placed 55 /
65 / 70 cm out × 1.2 / 1.5 / 2.0 s, default settings (balance "feet", limit_checks "adaptive").
Solve time is Ipopt's (solver.solve_time_s, every attempt and continuation step included), not
the build; CPU s is the process's for the whole solve_task.

`--compare`: every variant (and the seed lift) is solved twice in turn, with the limit-check
rounds as they are ("now") and as they were before the exchange of check slots ("before":
refine.EXCHANGE off, refine.MAX_ROUNDS 6), the order alternating, so that both see the same
load; the table gives both, their ratio and the largest joint-angle difference between the two
motions. Writes the same tables as Markdown (docs/workplace.md and docs/benchmarks.md link it).
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from liftsim import refine
from liftsim.model.subjects import body_for_subject
from liftsim.problem.errors import SolveFailed
from liftsim.problem.task import SEED_TASK
from liftsim.solve import solve_task

SUBJECT = {"stature_m": 1.60, "mass_kg": 55.0}
MASSES_KG, OUT_M, DURATIONS_S = (8.0, 12.0, 16.0), (0.55, 0.65, 0.70), (1.2, 1.5, 2.0)
WHERE = ("failed guesses", "first solve", "rounds", "continuation", "collocation")
BEFORE = {"EXCHANGE": False, "MAX_ROUNDS": 6}  # the rounds before the exchange of slots


def variant(mass_kg: float, out_m: float, duration_s: float, surfaces=None) -> dict:
    ah = body_for_subject(SUBJECT).ankle_height
    task = {"name": f"floor to bench {mass_kg:g} kg {100 * out_m:.0f} cm {duration_s:g} s",
            "box": {"depth": 0.30, "height": 0.30, "mass": mass_kg},
            "start": {"x": 0.35, "y": round(0.15 - ah, 6)}, "end": {"x": out_m, "y": round(1.00 - ah, 6)},
            "duration": duration_s, "subject": SUBJECT}
    if surfaces is not None:
        task["surfaces"] = surfaces
    return task


@contextlib.contextmanager
def path(which: str):
    """The limit-check rounds of `which` ("now" or "before") for the solves inside."""
    saved = {k: getattr(refine, k) for k in BEFORE}
    if which == "before":
        for k, v in BEFORE.items():
            setattr(refine, k, v)
    try:
        yield
    finally:
        for k, v in saved.items():
            setattr(refine, k, v)


def where_iterations(s: dict) -> dict:
    """Iterations by where they went: the paper transcription's guesses that did not give the
    motion, the returned attempt's first (node-only) solve and its limit-check rounds, the
    continuation's neighbours and warm starts, the collocation grids (the one that gave the motion
    and the ones tried before it, or those a failed solve tried)."""
    out = dict.fromkeys(WHERE, 0)
    on_grid = "transcription_fallback" in s
    attempts = s.get("paper_attempts") or s["attempts"]
    for a in attempts:
        near = a["initial_guess"].startswith(("neighbour", "warm from neighbour"))
        out["continuation" if near else "failed guesses"] += a["iterations"]
    if on_grid:  # the grid that gave the motion and the ones tried before it
        out["collocation"] = s["iterations"] + sum(g["iterations"] for g in s["transcription_fallback"].get("grids_tried", []))
    elif s.get("grids_tried"):  # no grid gave a motion: what they spent
        out["collocation"] = sum(g["iterations"] for g in s["grids_tried"])
    elif s["success"]:  # the last attempt gave the motion: its first solve and its rounds
        rounds = sum(r["iterations"] for r in (s.get("refinement") or {}).get("rounds", []))
        last = attempts[-1]["iterations"]
        out["continuation" if (s.get("continuation") or {}).get("from") else "failed guesses"] -= last
        out["first solve"], out["rounds"] = last - rounds, rounds
    return out


def run_one(task: dict) -> dict:
    c0, t0 = time.process_time(), time.perf_counter()
    try:
        r = solve_task(task)
    except SolveFailed as exc:
        r = exc.result
    s = r["solver"]
    grid = (s.get("transcription_fallback") or {}).get("to")
    via = f"collocation {grid['n_nodes']}" if grid else (s.get("continuation") or {}).get("from") or ""
    grids = (s.get("transcription_fallback") or s).get("grids_tried", [])  # the grids not taken
    return {"outcome": s["outcome"],
            "iterations": s["iterations"] + s.get("paper_iterations", 0) + sum(g["iterations"] for g in grids),
            "solve_time_s": s["solve_time_s"] + s.get("paper_solve_time_s", 0.0) + sum(g["solve_time_s"] for g in grids),
            "cpu_s": time.process_time() - c0, "wall_s": time.perf_counter() - t0, "reason": s.get("reason", ""),
            "via": via, "level": r["analysis"]["overall"]["level"], "where": where_iterations(s),
            "n_rounds": len((s.get("refinement") or {}).get("rounds", [])), "objective": s["objective"],
            "q": {j: np.asarray(v) for j, v in r["trajectory"]["joint_angles_deg"].items()}}


def max_angle_diff_deg(a: dict, b: dict) -> float:
    return float(max(np.max(np.abs(a["q"][j] - b["q"][j])) for j in a["q"]))


def summary(rows: list[dict]) -> dict:
    solved = [r for r in rows if r["outcome"] == "solved"]
    out = {k: sum(r["outcome"] == k for r in rows) for k in ("solved", "impossible", "not_found")}
    for key in ("solve_time_s", "iterations", "cpu_s"):
        vals = [r[key] for r in solved]
        out[key] = (float(np.median(vals)), float(max(vals))) if vals else (float("nan"), float("nan"))
    out["where"] = {w: sum(r["where"][w] for r in rows) for w in WHERE}
    return out


def seed_lift(runs: int, paths: list[str]) -> dict:
    """Median Ipopt time, iterations and CPU of the seed lift (default settings), warm, per path."""
    out = {p: {"solve_time_s": [], "iterations": [], "cpu_s": []} for p in paths}
    for k in range(runs):
        for p in paths if k % 2 == 0 else paths[::-1]:
            with path(p):
                r = run_one(SEED_TASK)
            for key in out[p]:
                out[p][key].append(r[key])
    return {p: {key: statistics.median(v) for key, v in d.items()} for p, d in out.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/figures/floor_to_bench_variants.md")
    ap.add_argument("--compare", action="store_true", help="also the rounds before, interleaved")
    ap.add_argument("--seed-runs", type=int, default=5)
    args = ap.parse_args(argv)
    paths = ["now", "before"] if args.compare else ["now"]
    load0 = os.getloadavg()
    for p in paths:  # build every solver first (excluded from the times)
        with path(p):
            run_one(SEED_TASK)
            run_one(variant(8.0, 0.55, 2.0))
    rows: dict[str, list[dict]] = {p: [] for p in paths}
    for k, (m, x, d) in enumerate(itertools.product(MASSES_KG, OUT_M, DURATIONS_S)):
        for p in paths if k % 2 == 0 else paths[::-1]:
            with path(p):
                row = {"mass_kg": m, "out_cm": 100 * x, "duration_s": d, **run_one(variant(m, x, d))}
            rows[p].append(row)
        line = "  ".join(f"{p}: {r['outcome']:9s} {r['iterations']:5d} it {r['solve_time_s']:6.2f} s {r['via']}"
                         for p, r in ((p, rows[p][-1]) for p in paths))
        if args.compare:
            line += f"  max Δq {max_angle_diff_deg(rows['now'][-1], rows['before'][-1]):.2f}°"
        print(f"{m:4.0f} kg {100 * x:3.0f} cm {d:3.1f} s  {line}", flush=True)
    seed = seed_lift(args.seed_runs, paths)
    load1 = os.getloadavg()
    sums = {p: summary(rows[p]) for p in paths}
    lines = _markdown(rows, sums, seed, paths, load0, load1)
    for ln in lines[lines.index("## Summary"):]:
        print(ln)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {out}")
    return 0


def _markdown(rows, sums, seed, paths, load0, load1) -> list[str]:
    both = len(paths) == 2
    lines = ["# The 27 floor-to-bench variants", "",
             "Made by `bench/bench_variants.py" + (" --compare" if both else "") + "` (one process, solvers built "
             "once; the machine may be shared with other jobs, so times are indicative: compare the columns of one "
             f"run). Load average (1 min) {load0[0]:.1f} at the start, {load1[0]:.1f} at the end, on "
             f"{os.cpu_count()} cores. The lift of `tests/solve/test_human_posture.py`, default settings. Iterations "
             "and solve time (Ipopt's) count every attempt: the paper transcription's guesses, a continuation's "
             "neighbours and a collocation fallback. *Via*: the easier neighbour a continuation started from, or "
             "the collocation grid the task was solved on (liftsim/continuation.py)."
             + (" *Before*: the limit-check rounds without the exchange of check slots (liftsim/refine.py, "
                "`EXCHANGE`), as they were; *now*: as they are. Max Δq: the largest joint-angle difference "
                "between the two motions over the lift." if both else ""), ""]
    head = "| box kg | placed cm out | duration s | " + " | ".join(
        f"{p}: outcome | {p}: iterations | {p}: solve s | {p}: via" for p in paths)
    lines += [head + (" | before ÷ now (solve s) | max Δq ° |" if both else " |"),
              "|" + "---|" * (3 + 4 * len(paths) + (2 if both else 0))]
    for k, r in enumerate(rows[paths[0]]):
        cells = [f"{r['mass_kg']:g}", f"{r['out_cm']:.0f}", f"{r['duration_s']:g}"]
        for p in paths:
            q = rows[p][k]
            cells += [q["outcome"], str(q["iterations"]), f"{q['solve_time_s']:.2f}", q["via"]]
        if both:
            a, b = rows["now"][k], rows["before"][k]
            cells += [f"{b['solve_time_s'] / a['solve_time_s']:.1f}×", f"{max_angle_diff_deg(a, b):.2f}"]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "## Summary", "",
              "| | " + " | ".join(paths) + (" | before ÷ now |" if both else " |"), "|---|" + "---|" * (len(paths) + both)]
    for label, key in (("solve s (solved): median", ("solve_time_s", 0)), ("solve s (solved): slowest", ("solve_time_s", 1)),
                       ("iterations (solved): median", ("iterations", 0)), ("iterations (solved): most", ("iterations", 1)),
                       ("CPU s of solve_task (solved): median", ("cpu_s", 0)), ("CPU s (solved): most", ("cpu_s", 1))):
        vals = [sums[p][key[0]][key[1]] for p in paths]
        fmt = "{:.0f}" if key[0] == "iterations" else "{:.3g}"
        lines.append(f"| {label} | " + " | ".join(fmt.format(v) for v in vals)
                     + (f" | {vals[1] / vals[0]:.2f}× |" if both else " |"))
    lines.append("| solved / impossible / not_found | " + " | ".join(
        f"{sums[p]['solved']} / {sums[p]['impossible']} / {sums[p]['not_found']}" for p in paths) + (" | |" if both else " |"))
    for w in WHERE:
        lines.append(f"| iterations, all 27: {w} | " + " | ".join(str(sums[p]["where"][w]) for p in paths)
                     + (" | |" if both else " |"))
    for label, key in (("seed lift: solve s (median)", "solve_time_s"), ("seed lift: iterations", "iterations"),
                       ("seed lift: CPU s of solve_task", "cpu_s")):
        vals = [seed[p][key] for p in paths]
        lines.append(f"| {label} | " + " | ".join(f"{v:.3g}" if key != "iterations" else f"{v:.0f}" for v in vals)
                     + (f" | {vals[1] / vals[0]:.2f}× |" if both else " |"))
    lines += _breakdown(rows[paths[0]], paths[0])
    lines += ["", "*Failed guesses*: the paper transcription's own guesses that did not give the motion (all of them "
              "when a continuation or the collocation grid did); *first solve* and *rounds*: the node-only solve and "
              "the limit-check rounds (liftsim/refine.py) of the guess that did; *continuation*: the neighbours' "
              "solves and the warm starts from them; *collocation*: the fallback grids' solves.", ""]
    return lines


def _breakdown(rows: list[dict], label: str) -> list[str]:
    """Where the iterations go, per variant (path `label`), and the medians over the solved ones:
    the typical variant, not only the slowest."""
    solved = [r for r in rows if r["outcome"] == "solved"]
    lines = ["", f"## Where the iterations go, per variant ({label})", "",
             "| box kg | placed cm out | duration s | iterations | " + " | ".join(WHERE)
             + " | number of rounds | ms per iteration (Ipopt) | CPU s of solve_task |", "|" + "---|" * (7 + len(WHERE))]
    for r in rows:
        lines.append(f"| {r['mass_kg']:g} | {r['out_cm']:.0f} | {r['duration_s']:g} | {r['iterations']} | "
                     + " | ".join(str(r["where"][w]) for w in WHERE)
                     + f" | {r['n_rounds']} | {1000 * r['solve_time_s'] / max(r['iterations'], 1):.1f} | {r['cpu_s']:.2f} |")
    if solved:
        med = lambda k: float(np.median([r[k] for r in solved]))  # noqa: E731
        lines.append(f"| median (solved) | | | {med('iterations'):.0f} | "
                     + " | ".join(f"{np.median([r['where'][w] for r in solved]):.0f}" for w in WHERE)
                     + f" | {med('n_rounds'):.0f} | {float(np.median([1000 * r['solve_time_s'] / max(r['iterations'], 1) for r in solved])):.1f}"
                     + f" | {med('cpu_s'):.2f} |")
        typical = sorted(solved, key=lambda r: r["iterations"])[len(solved) // 2]
        share = {w: typical["where"][w] / max(typical["iterations"], 1) for w in WHERE}
        lines += ["", f"The median variant by iterations ({typical['mass_kg']:g} kg, {typical['out_cm']:.0f} cm, "
                  f"{typical['duration_s']:g} s): {typical['iterations']} iterations, "
                  + ", ".join(f"{w} {100 * share[w]:.0f} %" for w in WHERE if typical["where"][w])
                  + f", in {typical['n_rounds']} limit-check rounds."]
    return lines


if __name__ == "__main__":
    sys.exit(main())
