"""Task extraction: the lift phase of a measured lift and the LiftSim task that asks for it.

Lift-off and placement come from the box centre's trace (else the wrist's):
- lift-off: from the trace's lowest sample (the box at rest, or the hands at the grasp), the
  first sample at which the trace has risen `rise_m` (1 cm) above that height, stepped back to
  the last sample still within `rest_m` (2 mm) of it;
- placement: the first sample after lift-off from which the trace stays within `settle_m`
  (1 cm, in x and y together) of its last sample; the whole remainder if it never settles.
The task's start and end are the measured wrist centre at those samples, in the ankle frame
(origin: the ankle centre averaged over the lift phase; +x forward, +y up). The subject is a
`ScaledSubject` (problem/task.py) from stature and mass where both are known, else "seed".

A task is refused (ExtractionError, naming the field) when the lift phase lasts less than
0.2 s or more than 30 s (a sampling glitch or a recording that is not one lift), when the wrist
ends within 2 cm of where it started (the box put back: nothing to predict), and otherwise by
the same validation and reach check as a task submitted to POST /jobs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from pydantic import ValidationError

from liftsim.measure.format import JOINTS, MeasuredLift
from liftsim.measure.motion import ankle_origin, joint_angles_rad
from liftsim.problem.errors import TaskUnreachable
from liftsim.problem.reach import check_reach
from liftsim.problem.task import normalise_task
from liftsim.problem.validation import validation_errors

RISE_M, REST_M, SETTLE_M = 0.01, 0.002, 0.01
LIFT_MIN_S, LIFT_MAX_S = 0.2, 30.0
MIN_TRAVEL_M = 0.02  # twice RISE_M: a wrist that ends closer to its start did not carry the box anywhere


class ExtractionError(ValueError):
    """No task for this measured lift: `errors` is [{field, message}], fields named as in the
    measured lift ("box", "points.wrist", "lift_phase") or in the task ("duration", "start.x")."""

    def __init__(self, errors: list[dict[str, str]]):
        super().__init__("; ".join(f"{e['field']}: {e['message']}" for e in errors))
        self.errors = errors

    @classmethod
    def of(cls, field: str, message: str) -> "ExtractionError":
        return cls([{"field": field, "message": message}])


@dataclass(frozen=True)
class LiftPhase:
    i_start: int
    i_end: int
    t_start_s: float
    t_end_s: float
    traced: str  # "box_com" or "wrist"

    @property
    def window(self) -> slice:
        return slice(self.i_start, self.i_end + 1)

    @property
    def duration_s(self) -> float:
        return self.t_end_s - self.t_start_s


def _wrist_xy(m: MeasuredLift) -> np.ndarray:
    if m.points is not None:
        return np.asarray(m.points["wrist"], dtype=float)
    raise ExtractionError.of("points.wrist", "points.wrist is needed to place the task's start and end "
                             "(or give box_com and points)")


def lift_phase(m: MeasuredLift, rise_m: float = RISE_M, rest_m: float = REST_M,
               settle_m: float = SETTLE_M) -> LiftPhase:
    traced = "box_com" if m.box_com is not None else "wrist"
    xy = np.asarray(m.box_com, dtype=float) if m.box_com is not None else _wrist_xy(m)
    y = xy[:, 1]
    i_low = int(np.argmin(y))
    up = i_low + np.nonzero(y[i_low:] > y[i_low] + rise_m)[0]
    if len(up) == 0:
        raise ExtractionError.of("box_com" if traced == "box_com" else "points.wrist",
                                 f"{traced} never rises {100 * rise_m:.0f} cm above its lowest point: no lift found")
    i0 = int(up[0])
    while i0 > i_low and y[i0 - 1] > y[i_low] + rest_m:
        i0 -= 1
    i0 = max(i0 - 1, i_low)
    far = np.nonzero(np.hypot(*(xy - xy[-1]).T) > settle_m)[0]
    i1 = int(far[-1]) + 1 if len(far) else len(y) - 1
    i1 = min(max(i1, i0 + 2), len(y) - 1)
    t = m.t_s
    return LiftPhase(i0, i1, float(t[i0]), float(t[i1]), traced)


def subject_of(m: MeasuredLift) -> Any:
    s = m.subject
    if s.stature_m is not None and s.mass_kg is not None:
        return {"stature_m": s.stature_m, "mass_kg": s.mass_kg, "table": "de_leva_1996"}
    return "seed"


def extract_task(m: MeasuredLift, phase: LiftPhase | None = None, **overrides: Any) -> dict[str, Any]:
    """The LiftSim task (plain JSON, validated) for the measured lift's lift phase."""
    phase = phase or lift_phase(m)
    if not LIFT_MIN_S <= phase.duration_s <= LIFT_MAX_S:
        raise ExtractionError.of("lift_phase", f"the lift phase lasts {phase.duration_s:.3g} s "
                                 f"(t = {phase.t_start_s:.6g} to {phase.t_end_s:.6g} s); a lift lasts {LIFT_MIN_S:g} to {LIFT_MAX_S:g} s")
    if m.box is None or m.box.depth_m is None or m.box.height_m is None:
        raise ExtractionError.of("box", "box.mass_kg, box.depth_m and box.height_m are needed for a task")
    origin = ankle_origin(m, phase.window)
    wrist = _wrist_xy(m) - origin
    travel_m = float(np.hypot(*(wrist[phase.i_end] - wrist[phase.i_start])))
    if travel_m < MIN_TRAVEL_M:
        raise ExtractionError.of("end", f"the wrist ends {100 * travel_m:.1f} cm from where it started "
                                 f"(under {100 * MIN_TRAVEL_M:.0f} cm): the box was not carried anywhere")
    task = {
        "name": f"{m.name} (measured)"[:200],
        "box": {"depth": m.box.depth_m, "height": m.box.height_m, "mass": m.box.mass_kg},
        "start": {"x": round(float(wrist[phase.i_start, 0]), 4), "y": round(float(wrist[phase.i_start, 1]), 4)},
        "end": {"x": round(float(wrist[phase.i_end, 0]), 4), "y": round(float(wrist[phase.i_end, 1]), 4)},
        "duration": round(phase.duration_s, 4),
        "subject": subject_of(m),
    }
    task.update(overrides)
    try:
        normalised = normalise_task(task)
        check_reach(normalised)  # the check POST /jobs makes (api/routes_jobs.check_reachable)
    except ValidationError as exc:
        raise ExtractionError(validation_errors(exc.errors(), task)) from None
    except TaskUnreachable as exc:
        raise ExtractionError.of(exc.field, str(exc)) from None
    return normalised


def extraction_summary(m: MeasuredLift, phase: LiftPhase | None = None) -> dict[str, Any]:
    """Lift phase, start/end posture (q, degrees) and the task, for reports and the API."""
    phase = phase or lift_phase(m)
    q = np.degrees(joint_angles_rad(m))
    return {
        "lift_phase": {"t_start_s": phase.t_start_s, "t_end_s": phase.t_end_s, "duration_s": phase.duration_s,
                       "i_start": phase.i_start, "i_end": phase.i_end, "traced": phase.traced},
        "start_posture_deg": {j: float(q[phase.i_start, i]) for i, j in enumerate(JOINTS)},
        "end_posture_deg": {j: float(q[phase.i_end, i]) for i, j in enumerate(JOINTS)},
        "task": extract_task(m, phase),
    }
