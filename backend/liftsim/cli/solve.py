"""`liftsim solve TASK.json [-o RESULT.json]` (contract: CLI).

Exit codes: 0 solved; 2 invalid task (the field is named); 3 unreachable target; 4 no motion
(solver.outcome "impossible" or "not_found"; the result is still written with -o, solver.success
false); 1 unreadable file. `--redesign`: analysis.redesign for a verdict that is not acceptable.
"""

from __future__ import annotations

import json
import sys

import numpy as np

EXIT_OK, EXIT_IO, EXIT_INVALID, EXIT_UNREACHABLE, EXIT_SOLVER = 0, 1, 2, 3, 4


def _fail(code: int, msg: str) -> int:
    print(f"liftsim solve: {msg}", file=sys.stderr)
    return code


def _fallback_line(s: dict) -> list[str]:
    """For a result the collocation grid gave: the note, the paper transcription's attempts before
    it, and the grids tried and not taken, in either pass (solver.transcription_fallback); else
    nothing."""
    fallback = s.get("transcription_fallback")
    if not fallback:
        return []
    grids = "".join(f"; the {g['n_nodes']}-node grid{' from the nearest motion' if g.get('warm_only') else ''}: "
                    f"{g['outcome']} ({g['iterations']} iterations)" for g in fallback.get("grids_tried", []))
    return [f"fallback    {fallback['note']}; the paper transcription's {s.get('paper_iterations', 0)} iterations "
            f"took {s.get('paper_solve_time_s', 0.0):.3f} s{grids}"]


def summary(result: dict) -> str:
    s = result["solver"]
    lines = [
        f"task        {result['task'].get('name', '')}  ({result['task']['transcription']['kind']}, "
        f"objective {s.get('objective_name')})",
        f"status      {s['status']}  success={s['success']}  iterations={s['iterations']}",
        f"objective   {s['objective']:.6g}   ankle Στ² at nodes {s['objective_terms']['ankle_torque_sum_sq_nodes_Nm2']:.4g} N²m²"
        + (f"   secondary {s['secondary_term']['kind']} ×{s['secondary_term']['weight']}" if s.get("secondary_term") else ""),
        f"times       build {s['build_time_s']:.3f} s   solve {s['solve_time_s']:.3f} s   "
        f"variables {s['n_variables']}   max violation {s['constraint_violation']:.2e}",
        *_fallback_line(s),
        "peak torque (dense samples):",
    ]
    # the numbers come from liftsim.analysis (joint load, balance), not recomputed here
    analysis = result["analysis"]
    for j, load in analysis["joint_load"]["joints"].items():
        lo, hi = load["limit_Nm"]
        lines.append(f"  {j:<9} {load['peak_torque_Nm']:8.1f} N·m at t = {load['peak_time_s']:.2f} s   "
                     f"(limits {lo:.0f} / {hi:.0f})")
    bal = analysis["balance"]
    i = int(np.argmin(bal["margin_m"]))
    tma = result["trajectory"]["tma"][i]
    lines.append(f"balance     min TMA margin {bal['min_margin_m'] * 100:.1f} cm at t = {bal['min_margin_time_s']:.2f} s "
                 f"(TMA {tma * 100:.1f} cm; heel {bal['heel_x'] * 100:.1f}, toe {bal['toe_x'] * 100:.1f} cm)")
    if s.get("min_dense_clearance_m") is not None:
        lines.append(f"collision   min body–box clearance {s['min_dense_clearance_m'] * 100:.1f} cm at "
                     f"t = {s['min_dense_clearance_t_s']:.2f} s ({s.get('min_dense_clearance_segment', '')}; "
                     "exact, dense samples; negative = penetration)")
    act = s.get("active_limits") or []
    if act:
        lines.append("active limits: " + "; ".join(
            f"{a['kind']} {a['joint']} {a['bound']} ({len(a['t'])} nodes)" for a in act))
    if analysis.get("verdicts"):  # the same verdict lines as the web view (docs/ergonomics.md)
        lines += ["verdicts:"] + [f"  {v}" for v in analysis["verdicts"]]
    return "\n".join(lines)


def solve_command(args) -> int:
    from pydantic import ValidationError

    from liftsim.problem.errors import SolveFailed, TaskUnreachable

    try:
        text = sys.stdin.read() if args.task == "-" else open(args.task, encoding="utf-8").read()
    except OSError as exc:
        return _fail(EXIT_IO, f"cannot read {args.task}: {exc.strerror}")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        return _fail(EXIT_INVALID, f"invalid task: not JSON ({exc.msg} at line {exc.lineno})")
    from liftsim.solve import solve_task

    code, result = EXIT_OK, None
    try:
        result = solve_task(data, capacity=getattr(args, "capacity", None))
    except ValidationError as exc:
        from liftsim.problem.validation import error_text

        return _fail(EXIT_INVALID, f"invalid task: {error_text(exc, data)}")
    except TaskUnreachable as exc:
        return _fail(EXIT_UNREACHABLE, f"unreachable: {exc.field}: {exc}")
    except SolveFailed as exc:
        code, result = EXIT_SOLVER, exc.result
        outcome = (exc.result or {}).get("solver", {}).get("outcome", "not_found")
        _fail(EXIT_SOLVER, f"{outcome}: {exc.reason}" if outcome != "impossible" else exc.reason)
    if getattr(args, "redesign", False) and result is not None:
        from liftsim import redesign as rd

        if rd.needs_redesign(result):
            def progress(done: int, planned: int, field: str) -> None:
                print(f"liftsim solve: redesign: {done} re-solves (at most {planned}; now {field})", file=sys.stderr)

            items = rd.redesign(data, result if code == EXIT_OK else None, rd.local_solver(solve_task), progress,
                                confirm=rd.local_confirm(solve_task))
            rd.attach(result, items)
            print(f"redesign    {result['analysis']['redesign_text']}", file=sys.stderr if code else sys.stdout)
    if args.output and result is not None:
        with open(args.output, "w", encoding="utf-8") as fh:
            json.dump(result, fh)
    if not getattr(args, "quiet", False) and result is not None and code == EXIT_OK:
        print(summary(result))
    return code
