"""What a listing shows of a measured lift, computed once at upload and stored beside it, so a
listing never decodes the recording itself (db/models.py Measurement.summary)."""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from liftsim.measure.format import MeasuredLift
from liftsim.measure.task import ExtractionError, extraction_summary, lift_phase

KINEMATICS = ("points", "body_angle_deg", "joint_angles_deg")


def measurement_summary(m: MeasuredLift) -> dict[str, Any]:
    """JSON-ready: sample count, time span, kinematics, subject, box, lift phase, task or why not."""
    phase, task, err = None, None, None
    try:
        ph = lift_phase(m)
        phase = {"t_start_s": ph.t_start_s, "t_end_s": ph.t_end_s, "duration_s": ph.duration_s, "traced": ph.traced}
        s = extraction_summary(m, ph)
        task = s["task"]
        phase.update(start_posture_deg=s["start_posture_deg"], end_posture_deg=s["end_posture_deg"])
    except (ExtractionError, ValueError, ValidationError) as exc:
        err = str(exc).splitlines()[0][:300]
    return {
        "n_samples": len(m.t_s),
        "t_span_s": [m.t_s[0], m.t_s[-1]],
        "duration_s": m.t_s[-1] - m.t_s[0],
        "kinematics": next(k for k in KINEMATICS if getattr(m, k) is not None),
        "has_box_com": m.box_com is not None,
        "has_force_plate": m.cop_x_m is not None or m.grf_N is not None,
        "subject": m.subject.model_dump(),
        "box": m.box.model_dump() if m.box else None,
        "lift_phase": phase,
        "task": task,
        "task_error": err,
    }


def unreadable_summary(reason: str) -> dict[str, Any]:
    """The summary of a stored recording that no longer passes validation (stored by an older
    release): listed with the reason instead of failing the whole listing."""
    return {"n_samples": 0, "t_span_s": [0.0, 0.0], "duration_s": 0.0, "kinematics": "points", "has_box_com": False,
            "has_force_plate": False, "subject": {}, "box": None, "lift_phase": None, "task": None,
            "task_error": f"stored recording does not pass validation: {reason}"[:300]}
