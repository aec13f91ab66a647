"""Sweep persistence: a sweep row holding its spec and grid, and one queued job per grid point
(enqueued through db/queue.py, the one module that changes a job's status). The caller commits."""

from __future__ import annotations

import uuid
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from liftsim.db import queue
from liftsim.db.models import Job, Result, Sweep
from liftsim.problem.structure import structure_key


class SweepNotFound(LookupError):
    pass


def create(session: Session, owner: str, *, name: str | None, base_task: dict[str, Any],
           grid: dict[str, list[Any]], points: list, max_attempts: int) -> Sweep:
    """A sweep and the queued job of each point (`points`: liftsim.sweep.SweepPoint, each with
    its normalised task). `spec` keeps {name, base_task, grid, points: [{index, point, job_id}],
    structure_keys}."""
    sweep = Sweep(id=str(uuid.uuid4()), owner=owner, spec={})
    session.add(sweep)
    session.flush()
    entries = []
    for p in points:
        job, _ = queue.enqueue(session, p.task, owner, sweep_id=sweep.id, max_attempts=max_attempts)
        entries.append({"index": p.index, "point": p.point, "job_id": job.id})
    sweep.spec = {"name": name, "base_task": base_task, "grid": grid, "points": entries,
                  "structure_keys": sorted({structure_key(p.task) for p in points})}
    return sweep


def get(session: Session, sweep_id: str, owner: str) -> Sweep:
    """The sweep, or SweepNotFound (also when it belongs to another owner)."""
    sweep = session.scalar(select(Sweep).where(Sweep.id == sweep_id, Sweep.owner == owner))
    if sweep is None:
        raise SweepNotFound(sweep_id)
    return sweep


def jobs_and_results(session: Session, sweep_id: str) -> tuple[dict[str, Job], dict[str, str]]:
    """({job id: job} of the sweep, {job id: result ETag} of those with a stored result)."""
    jobs = {j.id: j for j in session.scalars(select(Job).where(Job.sweep_id == sweep_id))}
    if not jobs:
        return jobs, {}
    return jobs, dict(session.execute(select(Result.job_id, Result.etag).where(Result.job_id.in_(list(jobs)))).all())


def newest(session: Session, owner: str, limit: int) -> tuple[list[Sweep], int]:
    """(the owner's `limit` newest sweeps, how many the owner has)."""
    sweeps = list(session.scalars(select(Sweep).where(Sweep.owner == owner).order_by(Sweep.created_at.desc()).limit(limit)))
    return sweeps, session.scalar(select(func.count()).select_from(Sweep).where(Sweep.owner == owner))


def delete(session: Session, sweep_id: str, owner: str) -> int:
    """Remove the sweep and its jobs (with their results and scenes); SweepNotFound as `get`.
    Returns how many jobs went."""
    sweep = get(session, sweep_id, owner)
    n_jobs = queue.delete_jobs(session, owner, sweep_id=sweep_id)
    session.delete(sweep)
    session.flush()
    return n_jobs
