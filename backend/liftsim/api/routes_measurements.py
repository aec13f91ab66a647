"""/api/v1/measurements: upload a measured lift, read it, make its task, compare it with a job.

Owner scoping as in routes_jobs: another owner's measurement is a 404, never a 403. The format
and the importers are described in docs/measurements.md.
"""

from __future__ import annotations

import json
import uuid
from typing import Annotated, Any, Literal

from fastapi import APIRouter, Query, Request
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from sqlalchemy import func, select

from liftsim.api.deps import OwnerDep, ReadDB, SettingsDep
from liftsim.api.errors import ProblemError, problem_responses, validation_errors, validation_problem
from liftsim.api.schemas import iso
from liftsim.db.engine import write_session
from liftsim.db.models import Measurement
from liftsim.api.routes_analysis import _result_or_404
from liftsim.measure.compare import compare_lift
from liftsim.measure.format import MeasuredLift
from liftsim.measure.importers import read_any
from liftsim.measure.task import extract_task, extraction_summary, lift_phase
from liftsim.problem.validation import error_text

router = APIRouter(tags=["measurements"])
SourceFormat = Literal["json", "csv", "trc", "mot", "sto", "c3d"]
M404 = problem_responses(401, 404)


class MeasurementPublic(BaseModel):
    id: str
    name: str
    source_format: SourceFormat
    created_at: str
    n_samples: int
    t_span_s: list[float] = Field(description="[first, last] sample time")
    kinematics: Literal["points", "body_angle_deg", "joint_angles_deg"]
    has_box_com: bool
    has_force_plate: bool
    subject: dict[str, Any]
    box: dict[str, Any] | None = None
    lift_phase: dict[str, Any] | None = Field(None, description="box lift-off to placement (null when not found)")
    task: dict[str, Any] | None = Field(None, description="the LiftSim task of the lift phase (null when it cannot be made)")
    task_error: str | None = Field(None, description="why there is no task (e.g. box dimensions missing)")
    links: dict[str, str]


class MeasurementsPublic(BaseModel):
    data: list[MeasurementPublic]
    count: int


def _public(row: Measurement) -> MeasurementPublic:
    m = MeasuredLift.model_validate(row.data)
    phase, task, err = None, None, None
    try:
        ph = lift_phase(m)
        phase = {"t_start_s": ph.t_start_s, "t_end_s": ph.t_end_s, "duration_s": ph.duration_s, "traced": ph.traced}
        s = extraction_summary(m, ph)
        task = s["task"]
        phase.update(start_posture_deg=s["start_posture_deg"], end_posture_deg=s["end_posture_deg"])
    except (ValueError, ValidationError) as exc:
        err = error_text(exc, max_chars=300)
    kin = next(k for k in ("points", "body_angle_deg", "joint_angles_deg") if getattr(m, k) is not None)
    base = f"/api/v1/measurements/{row.id}"
    return MeasurementPublic(
        id=row.id, name=row.name, source_format=row.source_format, created_at=iso(row.created_at),
        n_samples=len(m.t_s), t_span_s=[m.t_s[0], m.t_s[-1]], kinematics=kin, has_box_com=m.box_com is not None,
        has_force_plate=m.cop_x_m is not None or m.grf_N is not None, subject=m.subject.model_dump(),
        box=m.box.model_dump() if m.box else None, lift_phase=phase, task=task, task_error=err,
        links={"self": base, "data": f"{base}/data", "task": f"{base}/task", "compare": f"{base}/compare?job_id="})


def _get(session, measurement_id: str, owner: str) -> Measurement:
    row = session.get(Measurement, measurement_id)
    if row is None or row.owner != owner:
        raise ProblemError(404, f"no measurement {measurement_id}")
    return row


_UPLOAD_BODY = {
    "requestBody": {
        "required": True,
        "description": "the file itself: a liftsim.measured_lift/1 JSON document, its CSV variant, an OpenSim "
                       ".trc/.mot/.sto or a C3D file (pick with ?format=)",
        "content": {"application/json": {"schema": {"$ref": "#/components/schemas/MeasuredLift"}},
                    "text/csv": {"schema": {"type": "string"}},
                    "text/plain": {"schema": {"type": "string"}},
                    "application/octet-stream": {"schema": {"type": "string", "format": "binary"}}},
    }
}


@router.post("/measurements", status_code=201, response_model=MeasurementPublic, summary="Upload a measured lift",
             openapi_extra=_UPLOAD_BODY, responses=problem_responses(401, 413, 422))
async def upload_measurement(
    request: Request,
    owner: OwnerDep,
    settings: SettingsDep,
    format: Annotated[SourceFormat, Query(description="the body's format")] = "json",
    name: Annotated[str | None, Query(max_length=200)] = None,
    stature_m: Annotated[float | None, Query(ge=1.2, le=2.2, description="overrides the file's subject.stature_m")] = None,
    mass_kg: Annotated[float | None, Query(ge=30, le=160)] = None,
    sex: Annotated[Literal["male", "female"] | None, Query()] = None,
    box_mass_kg: Annotated[float | None, Query(ge=0, le=60)] = None,
    box_depth_m: Annotated[float | None, Query(gt=0, le=1.5)] = None,
    box_height_m: Annotated[float | None, Query(gt=0, le=1.5)] = None,
    box_markers: Annotated[str | None, Query(max_length=500, description="comma-separated marker names (trc, c3d) whose mean is the box centre")] = None,
):
    raw = await request.body()
    kw = {"box_markers": tuple(b.strip() for b in box_markers.split(",") if b.strip())} if box_markers and format in ("trc", "c3d") else {}
    try:
        m = read_any(f"upload.{format}", raw, **kw)
    except ValidationError as exc:
        try:
            body = json.loads(raw) if format == "json" else None
        except ValueError:
            body = None
        return validation_problem(validation_errors(exc.errors(), body))
    except (ValueError, UnicodeDecodeError) as exc:
        return validation_problem([{"field": "body", "message": str(exc)[:500]}])
    data = m.model_dump(mode="json", exclude_none=True)
    subject = {**data.get("subject", {}), **{k: v for k, v in (("stature_m", stature_m), ("mass_kg", mass_kg), ("sex", sex)) if v is not None}}
    box = {**(data.get("box") or {}), **{k: v for k, v in (("mass_kg", box_mass_kg), ("depth_m", box_depth_m), ("height_m", box_height_m)) if v is not None}}
    data.update(subject=subject, **({"box": box} if box else {}), **({"name": name} if name else {}))
    try:
        m = MeasuredLift.model_validate(data)
    except ValidationError as exc:
        return validation_problem(validation_errors(exc.errors(), data))
    row = Measurement(id=str(uuid.uuid4()), owner=owner, name=m.name, source_format=format,
                      data=m.model_dump(mode="json", exclude_none=True))
    with write_session(settings.database_url) as session:
        session.add(row)
        session.flush()
        body = _public(row)
    from fastapi.responses import JSONResponse

    return JSONResponse(body.model_dump(), status_code=201, headers={"Location": f"/api/v1/measurements/{row.id}"})


@router.get("/measurements", response_model=MeasurementsPublic, summary="List your measurements, newest first",
            responses=problem_responses(401, 422))
def list_measurements(owner: OwnerDep, session: ReadDB, limit: Annotated[int, Query(ge=1, le=100)] = 50):
    count = session.scalar(select(func.count()).select_from(Measurement).where(Measurement.owner == owner))
    rows = session.scalars(select(Measurement).where(Measurement.owner == owner)
                           .order_by(Measurement.created_at.desc(), Measurement.id.desc()).limit(limit))
    return MeasurementsPublic(data=[_public(r) for r in rows], count=count)


@router.get("/measurements/{measurement_id}", response_model=MeasurementPublic, summary="A measurement's summary",
            responses=M404)
def read_measurement(measurement_id: str, owner: OwnerDep, session: ReadDB):
    return _public(_get(session, measurement_id, owner))


@router.get("/measurements/{measurement_id}/data", summary="The measured lift (liftsim.measured_lift/1 JSON)",
            responses={200: {"content": {"application/json": {"schema": {"$ref": "#/components/schemas/MeasuredLift"}}}}, **M404})
def read_measurement_data(measurement_id: str, owner: OwnerDep, session: ReadDB):
    return _get(session, measurement_id, owner).data


class TaskOptions(BaseModel):
    """Optional body of POST /measurements/{id}/task (measure/task.py, extract_task)."""

    model_config = ConfigDict(extra="forbid")
    postures: list[Literal["start", "end"]] = Field(
        default_factory=list, max_length=2, description="the ends whose recorded joint angles go into the task's postures")
    body: Literal["scaled", "recording"] = Field(
        "scaled", description='"recording": the subject carries the recording\'s segment lengths (subject.segments_m)')


@router.post("/measurements/{measurement_id}/task", summary="The LiftSim task of the measured lift phase",
             responses={200: {"description": "{task, lift_phase, start_posture_deg, end_posture_deg}"},
                        **problem_responses(401, 404, 422)})
def measurement_task(measurement_id: str, owner: OwnerDep, session: ReadDB, options: TaskOptions | None = None):
    m = MeasuredLift.model_validate(_get(session, measurement_id, owner).data)
    try:
        return extraction_summary(m, **(options.model_dump() if options else {}))
    except ValueError as exc:
        msg = str(exc)
        field = ("box" if msg.startswith("box.") else "subject" if msg.startswith("subject.")
                 else "box_com" if "never rises" in msg else "points")
        return validation_problem([{"field": field, "message": msg[:500]}])


@router.get("/measurements/{measurement_id}/compare", summary="Compare a job's result with the measured lift",
            responses={200: {"description": "per-angle RMSE, correlation, start/end errors; COP vs TMA; "
                                            "the measured lift's verdicts"}, **problem_responses(401, 404, 422)})
def compare_measurement(measurement_id: str, owner: OwnerDep, session: ReadDB,
                        job_id: Annotated[str, Query(max_length=36, description="a succeeded job of yours")]):
    m = MeasuredLift.model_validate(_get(session, measurement_id, owner).data)
    result = _result_or_404(session, job_id, owner)
    try:
        out = compare_lift(result, m)
    except ValueError as exc:
        return validation_problem([{"field": "measurement", "message": str(exc)[:500]}])
    out["job_id"], out["measurement_id"] = job_id, measurement_id
    return out


@router.get("/measurements/{measurement_id}/feasibility",
            summary="Which of the model's constraints the measured lift breaks, and its objective terms",
            responses={200: {"description": "broken constraints (what, by how much, when) of the recorded motion on "
                                            "the task's body; objective terms on the recording and the prediction"},
                       **problem_responses(401, 404, 422)})
def measurement_feasibility(
        measurement_id: str, owner: OwnerDep, session: ReadDB,
        job_id: Annotated[str | None, Query(max_length=36, description="a succeeded job of yours: its task's body, "
                                                                       "and its prediction's objective terms")] = None):
    m = MeasuredLift.model_validate(_get(session, measurement_id, owner).data)
    result = _result_or_404(session, job_id, owner) if job_id else None
    # measure/feasibility evaluates the NLP's own constraint functions, so it loads CasADi: only here
    from liftsim.measure.feasibility import feasibility_report

    try:
        task = result["task"] if result else extract_task(m)
        out = feasibility_report(m, task, prediction=result)
    except ValueError as exc:
        return validation_problem([{"field": "measurement", "message": str(exc)[:500]}])
    out["job_id"], out["measurement_id"] = job_id, measurement_id
    return out
