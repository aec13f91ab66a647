"""The figures of docs/capacity.md: what percent capable reads on solved lifts, how it falls with
the box's mass, and what capacity "held" does to the two lifts of tests/solve/test_human_posture.py.

    .venv/bin/python bench/capacity_table.py [--out docs/figures/capacity_table.md] [--no-held]

Three tables:
1. The strength verdict on the floor-to-bench lift of tests/solve/test_human_posture.py, the seed
   lift at 4, 9 and 16 kg and the seed lift as a stoop (task `technique` "stoop"), all solved by
   default (capacity "read"): the constant-limit reading (analysis/overall.py's fallback on
   analysis/joint_load.py, the verdict before percent capable) beside percent capable
   (analysis/capable.py), with the active and passive parts of the peak torques.
2. Percent capable of women and men on the floor-to-bench lift at the masses of
   tests/solve/test_capable_lifts.py, with each group's limiting joint.
3. The two lifts of tests/solve/test_human_posture.py read and held (`solve_task(task,
   capacity=...)`): knee and trunk–thigh angle at lift-off and placement, the knee's re-bend, the
   share of the knee's extension made by half time (the points of that test), and the subject's
   need (analysis.strength_needed, or capable.subject when within). `--no-held` leaves it out
   (the held solves take most of the time).
4. Millard's three stoops held out (bench/postures_millard.py's "predicted" case, the recording's
   body), read and held: the mean segment-angle RMSE against the recording and the subject's need
   (also left out by `--no-held`).
"""

from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "solve"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import figures  # noqa: E402
from liftsim.analysis.overall import _strength  # noqa: E402  (the constant-limit reading)
from liftsim.problem.errors import SolveFailed  # noqa: E402
from liftsim.problem.task import SEED_TASK  # noqa: E402
from liftsim.solve import solve_task  # noqa: E402
from test_capable_lifts import MASSES_KG  # noqa: E402
from test_human_posture import FLOOR_TO_BENCH  # noqa: E402
from postures_millard import TRIALS  # noqa: E402


def millard_row(path: Path) -> list[object]:
    from liftsim.measure import from_json
    from liftsim.measure.compare import compare_lift
    from liftsim.measure.task import extract_task, lift_phase

    m = from_json(path.read_text())
    ph = lift_phase(m)
    task = extract_task(m, ph, body="recording", postures=(), during=())
    out, k = [path.stem], None
    for capacity in ("read", "held"):
        r = _solve(task, capacity)
        if isinstance(r, str):
            out.append(r)
            continue
        out.append(f"{compare_lift(r, m, ph, with_verdicts=False)['segment_angles']['mean_rmse_deg']:.2f}°")
        if capacity == "held":
            k = (r["analysis"].get("strength_needed") or {}).get("held_factor")
    return out + ["1 (within the subject's strength)" if k in (None, 1.0) else f"{k:.2f}"]


def lifts() -> list[tuple[str, dict]]:
    out = [("floor to bench, 12 kg", FLOOR_TO_BENCH)]
    for m in (4.0, 9.0, 16.0):
        t = copy.deepcopy(SEED_TASK)
        t["box"]["mass"] = m
        out.append((f"seed lift, {m:.0f} kg", t))
    out.append(("seed lift as a stoop, 9 kg", {**copy.deepcopy(SEED_TASK), "technique": "stoop"}))
    return out


def _peak(tr: dict, key: str, j: str) -> float:
    v = np.asarray(tr[key][j], dtype=float)
    return float(v[np.argmax(np.abs(v))])


def _solve(task: dict, capacity: str | None = None) -> dict | str:
    try:
        return solve_task(task, capacity=capacity)
    except SolveFailed as e:
        return f"not solved: {str(e)[:80]}…"


def verdict_row(name: str, task: dict) -> list[object]:
    r = _solve(task)
    if isinstance(r, str):
        return [name, r, "", "", "", ""]
    tr, a = r["trajectory"], r["analysis"]
    ang = tr["joint_angles_deg"]
    motion = f"lift-off knee {ang['knee'][0]:.0f}°, hip {ang['hip'][0]:.0f}°"
    torques = "; ".join(f"{j} {_peak(tr, 'joint_torques_Nm', j):.0f} = {_peak(tr, 'active_torques_Nm', j):.0f} "
                        f"active + passive up to {_peak(tr, 'passive_torques_Nm', j):.0f}" for j in ("knee", "hip"))
    before = _strength(a["joint_load"])
    c = a["capable"]
    now = (f"women {c['women']['percent']:.0f} % ({c['women']['joint']}, t = {c['women']['t_s']:.2f} s), "
           f"men {c['men']['percent']:.0f} % ({c['men']['joint']}, t = {c['men']['t_s']:.2f} s)")
    sub = c["subject"]
    share = f"{sub['peak_share']:.2f}× ({sub['joint']} {sub['side']})"
    level = next(x["level"] for x in a["overall"]["reasons"] if x["topic"] == "strength")
    return [name, motion, torques, f"{before[0]}: {before[1].removeprefix('Strength: ')}", f"{level}: {now}", share]


def mass_row(m: float) -> list[object]:
    task = copy.deepcopy(FLOOR_TO_BENCH)
    task["box"]["mass"] = m
    r = _solve(task)
    if isinstance(r, str):
        return [f"{m:.0f} kg", r, ""]
    c = r["analysis"]["capable"]
    return [f"{m:.0f} kg"] + [f"{c[g]['percent']:.0f} % ({c[g]['joint']}, t = {c[g]['t_s']:.2f} s)" for g in ("women", "men")]


def posture_row(name: str, task: dict, capacity: str) -> list[object]:
    r = _solve(task, capacity)
    if isinstance(r, str):
        return [f"{name}, {capacity}", r, "", "", "", ""]
    a = r["trajectory"]["joint_angles_deg"]
    knee, hip = np.asarray(a["knee"]), np.asarray(a["hip"])
    t = np.asarray(r["trajectory"]["t"])
    mid = int(np.searchsorted(t, t[-1] / 2))
    total = knee[0] - knee[-1]
    half = f"{100 * (knee[0] - knee[mid]) / total:.0f} %" if total > 0 else "does not extend"
    rebend = float(np.max(knee - np.minimum.accumulate(knee)))
    need = r["analysis"].get("strength_needed")
    if need:
        needs = f"{need['factor']:.2f} ({need['joint']} {need['side']}, t = {need['t_s']:.2f} s)"
        if need.get("held_factor") is not None:
            needs += f"; held at {need['held_factor']:.2f}"
    else:
        sub = r["analysis"]["capable"]["subject"]
        needs = f"{sub['peak_share']:.2f} ({sub['joint']} {sub['side']}, t = {sub['t_s']:.2f} s)"
    return [f"{name}, {capacity}", f"{knee[0]:.0f}°, {hip[0]:.0f}°", f"{knee[-1]:.0f}°, {hip[-1]:.0f}°",
            f"{rebend:.0f}°", half, needs]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=Path, default=figures.FIGURES / "capacity_table.md")
    ap.add_argument("--no-held", action="store_true", help="leave out table 3 (the held solves)")
    args = ap.parse_args()
    import time
    t0 = time.perf_counter()
    lines = ["## The strength verdict, before percent capable and now", "",
             "All solved by default (capacity \"read\"); \"before\" is the constant-limit reading, \"now\" "
             "analysis/capable.py's, on the same motion. The default subject is a 50th-percentile woman.", ""]
    rows = []
    for name, task in lifts():
        rows.append(verdict_row(name, task))
        print(rows[-1], flush=True)
    lines += figures.table(["lift", "motion", "peak net torque, N·m (knee; hip)", "before: constant limit",
                            "now: percent capable", "default subject's share of her strength"], rows)
    lines += ["", "## Percent capable on the floor-to-bench lift by the box's mass", "",
              "The lift of tests/solve/test_human_posture.py at the masses of tests/solve/test_capable_lifts.py "
              "(each group's limiting joint and time in brackets).", ""]
    rows = []
    for m in MASSES_KG:
        rows.append(mass_row(m))
        print(rows[-1], flush=True)
    lines += figures.table(["box", "women", "men"], rows)
    if not args.no_held:
        lines += ["", "## The two lifts of tests/solve/test_human_posture.py, read and held", "",
                  "Knee and trunk–thigh angle at t = 0 and t = T, the knee's largest re-flexion after its minimum, "
                  "the share of the knee's extension made by half time (that test asks at least 50 %), and the "
                  "motion's need in times the subject's strength (held: and the factor it was solved at).", ""]
        rows = []
        for name, task in (("floor to bench", FLOOR_TO_BENCH), ("seed lift", SEED_TASK)):
            for capacity in ("read", "held"):
                rows.append(posture_row(name, task, capacity))
                print(rows[-1], flush=True)
        lines += figures.table(["lift, capacity", "lift-off knee, trunk–thigh", "placement knee, trunk–thigh",
                                "knee re-bend", "knee extension by half time", "needs (× the subject's strength)"], rows)
        lines += ["", "## Millard's stoops held out, read and held", "",
                  "Each stoop of Millard, Sreenivasa & Mombaur 2017 solved with nothing observed on the recording's body "
                  "(bench/postures_millard.py, \"predicted\"): the mean segment-angle RMSE against the recording.", ""]
        rows = []
        for path in TRIALS:
            rows.append(millard_row(path))
            print(rows[-1], flush=True)
        lines += figures.table(["trial", "read: mean RMSE", "held: mean RMSE", "held at k"], rows)
    figures.write(args.out, "Percent capable and capacity \"held\" on solved lifts",
                  "The figures of docs/capacity.md.", lines, time.perf_counter() - t0)


if __name__ == "__main__":
    main()
