"""/api/v1/jobs/{id}/redesign: what would make a job's task acceptable, asked for and read.

POST starts a redesign of an ended job whose verdict is not acceptable (or that found no
motion): a job of kind "redesign" on the worker pool (worker/redesign.py) that searches each
lever (liftsim/redesign.py) and solves each suggestion as a job of its own. It is asked for, not
run on every red job: the search runs up to 21 solves per lever (126 for the six), which the
owner's solve budget counts when it is asked for (db/quotas.py), so a sweep of red points does not
multiply it. GET reads its status, progress and (once done) its suggestions; /events streams
them. Once done the job's own result carries them too (analysis.redesign, docs/workplace.md).
"""

from __future__ import annotations

from typing import Any, Literal

from fastapi import APIRouter, Body, Depends, Request
from fastapi.responses import JSONResponse
from pydantic import BaseModel, ConfigDict, Field

from liftsim.api.content_type import json_body
from liftsim.api.deps import OwnerDep, ReadDB, SettingsDep
from liftsim.api.errors import ProblemError, problem_responses, validation_problem
from liftsim.api.routes_events import event_stream
from liftsim.api.schemas import iso
from liftsim.db import queue, quotas, redesigns
from liftsim.db.engine import read_session, write_session
from liftsim.db.models import Job
from liftsim.db.status import ACTIVE_STATUSES, JobStatus
from liftsim.redesign import LEVER_FIELDS, needs_redesign, planned_solves

router = APIRouter(tags=["jobs"])

Lever = Literal["box.mass", "start.x", "end.x", "start.y", "end.y", "duration"]


class RedesignCreate(BaseModel):
    model_config = ConfigDict(extra="forbid")
    levers: list[Lever] = Field(list(LEVER_FIELDS), min_length=1, max_length=len(LEVER_FIELDS),
                                description="the levers to search, each on its own (default: all six)")


class Suggestion(BaseModel):
    field: str = Field(description='the task field changed, a dotted path ("box.mass", "end.x", ...)')
    value: float = Field(description="its new value, in the task's units")
    level: Literal["ok", "warn", "high", "bad"] = Field(description="the verdict of that changed task, solved cold")
    target: Literal["ok", "warn"] = Field(description='what the lever aimed at: "warn" where acceptable is out of '
                                                      "reach along it")
    job: str | None = Field(description="the job that solved the changed task (open it as any job); null once "
                                        "that job was deleted")
    solves: int = Field(description="solves this lever took")
    exact: bool = Field(description="true: the smallest step on the lever's grid (the bisection closed)")


class RedesignPublic(BaseModel):
    id: str
    job_id: str = Field(description="the job redesigned")
    status: JobStatus
    progress: dict[str, Any] | None = Field(None, description="after each solve: phase, solves_done, solves_max "
                                                              "(the most the search runs), lever, elapsed_s")
    error: str | None = None
    created_at: str
    started_at: str | None = None
    finished_at: str | None = None
    levers: list[str]
    planned_solves: int = Field(description="the most solves the search runs (what the solve budget counts)")
    suggestions: list[Suggestion] | None = Field(None, description="once succeeded: per lever that reaches "
                                                                   "acceptable (or caution), the smallest change")
    text: str | None = Field(None, description='once succeeded: the verdict sentence ("acceptable at ≤ 9.5 kg, or '
                                               'with the bench 12 cm closer, ...")')
    links: dict[str, str]


def _public(driver: Job, result: dict | None) -> RedesignPublic:
    base = f"/api/v1/jobs/{driver.parent_id}"
    return RedesignPublic(
        id=driver.id, job_id=driver.parent_id, status=driver.status, progress=driver.progress, error=driver.error,
        created_at=iso(driver.created_at), started_at=iso(driver.started_at), finished_at=iso(driver.finished_at),
        levers=driver.task["levers"], planned_solves=driver.task["planned_solves"],
        suggestions=(result or {}).get("suggestions"), text=(result or {}).get("text"),
        links={"self": f"{base}/redesign", "events": f"{base}/redesign/events", "job": base})


def _read(session, driver: Job) -> RedesignPublic:
    return _public(driver, redesigns.result_of(session, driver.id) if driver.status == JobStatus.succeeded else None)


@router.post("/jobs/{job_id}/redesign", status_code=202, response_model=RedesignPublic,
             summary="Ask what would make the job's task acceptable: each lever searched, each suggestion solved",
             responses={200: {"model": RedesignPublic, "description": "the redesign asked for earlier (running, or "
                                                                      "done with the same levers)"},
                        202: {"description": "queued; Location names it"},
                        **problem_responses(401, 404, 409, 413, 415, 422, 429)},
             dependencies=[Depends(json_body)])
def start_redesign(job_id: str, owner: OwnerDep, settings: SettingsDep,
                   body: RedesignCreate | None = Body(None)):
    levers = list(dict.fromkeys((body or RedesignCreate()).levers))
    with write_session(settings.database_url) as session:
        queue.lock_owner(session, owner)
        job = queue.get_job(session, job_id, owner)
        if job.status in ACTIVE_STATUSES:
            raise ProblemError(409, f"job {job_id} is still {job.status}; a redesign starts from its verdict")
        if job.status == JobStatus.cancelled:
            raise ProblemError(409, f"job {job_id} was cancelled: it has no verdict to redesign")
        if job.parent_id is not None:
            raise ProblemError(409, f"job {job_id} is a redesign's suggestion; redesign job {job.parent_id}")
        result = redesigns.result_of(session, job_id)
        if result is not None and not needs_redesign(result):
            raise ProblemError(409, f"job {job_id}'s verdict is acceptable: there is nothing to redesign")
        earlier = redesigns.newest(session, job_id)
        if earlier is not None and (earlier.status in ACTIVE_STATUSES or
                                    (earlier.status == JobStatus.succeeded and earlier.task["levers"] == levers)):
            return JSONResponse(_read(session, earlier).model_dump(), status_code=200,
                                headers={"Location": f"/api/v1/jobs/{job_id}/redesign"})
        planned = planned_solves(job.task, tuple(levers))
        if planned == 0:
            return validation_problem([{"field": "levers", "message": "none of these levers can move from the "
                                                                      "task's values"}])
        quotas.check_solves(session, owner, planned, settings.max_queued_solves_per_user, field="levers")
        quotas.check_storage(session, owner, settings.max_job_bytes_per_user)
        driver = redesigns.create(session, job, levers, planned, settings.max_attempts)
        public = _read(session, driver)
    return JSONResponse(public.model_dump(), status_code=202, headers={"Location": public.links["self"]})


def _driver(session, job_id: str, owner: str) -> Job:
    queue.get_job(session, job_id, owner)
    driver = redesigns.newest(session, job_id)
    if driver is None:
        raise ProblemError(404, f"job {job_id} has no redesign (POST /jobs/{job_id}/redesign asks for one)")
    return driver


@router.get("/jobs/{job_id}/redesign", response_model=RedesignPublic,
            summary="The job's redesign: status, progress and (once done) its suggestions",
            responses=problem_responses(401, 404))
def read_redesign(job_id: str, owner: OwnerDep, session: ReadDB):
    return _read(session, _driver(session, job_id, owner))


@router.post("/jobs/{job_id}/redesign/cancel", response_model=RedesignPublic,
             summary="Stop the job's redesign (its queued solves too)", responses=problem_responses(401, 404, 409))
def cancel_redesign(job_id: str, owner: OwnerDep, settings: SettingsDep):
    with write_session(settings.database_url) as session:
        driver = _driver(session, job_id, owner)
        if not queue.cancel_redesign(session, driver.id, job_id):
            raise ProblemError(409, f"the redesign of job {job_id} already {driver.status}")
        session.refresh(driver)
        return _read(session, driver)


def _snapshot(url: str, job_id: str, owner: str) -> tuple[str, dict] | None:
    with read_session(url) as session:
        try:
            driver = _driver(session, job_id, owner)
        except (queue.JobNotFound, ProblemError):
            return None
        return driver.id, _read(session, driver).model_dump(mode="json")


@router.get("/jobs/{job_id}/redesign/events", summary="The redesign's progress and status as Server-Sent Events",
            responses={200: {"description": "text/event-stream of `status` (the redesign, as GET) and `progress` "
                                            "events", "content": {"text/event-stream": {"schema": {"type": "string"}}}},
                       **problem_responses(401, 404, 429)})
async def redesign_events(job_id: str, request: Request, owner: OwnerDep, settings: SettingsDep):
    return await event_stream(request, owner, settings, lambda: _snapshot(settings.database_url, job_id, owner),
                              f"job {job_id} has no redesign")
