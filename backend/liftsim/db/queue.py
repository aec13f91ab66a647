"""The durable job queue: the ONE module that changes a job's status.

    queued ──claim──▶ running ──complete──▶ succeeded
      ▲                 │ ├──fail(retry, attempts left)──▶ queued
      └──release────────┘ ├──fail / lease lost for good──▶ failed
    cancel: queued|running ──▶ cancelled   (a running worker notices at its next heartbeat)
    delete: any status ──▶ no row            (likewise; its result and scene go with it)

A job's `kind` (db/status.py JobKind) says what it runs: a task's solve, a calibration's driver
or one inner solve of a calibration (db/calibrations.py), a redesign's driver or one of its
search solves (db/redesigns.py); all of them go through these states.

Which job a claim takes is db/fair_share.py's (owners take turns). Claims are one statement: ``UPDATE jobs SET ... WHERE id = (SELECT id ... LIMIT 1 FOR UPDATE
SKIP LOCKED) RETURNING ...`` on PostgreSQL; the same statement inside ``BEGIN IMMEDIATE`` on
SQLite (the writer lock makes it atomic). ``attempts`` is incremented by every claim and is
the lease's fencing token: heartbeats, progress and results are written only
``WHERE attempts = :token AND status = 'running'``, so a worker whose lease expired and was
re-claimed (or whose job was cancelled) can never overwrite the newer state.
Times are the workers'/APIs' UTC clocks: hosts sharing a database must be NTP-synchronised.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import json
import uuid
from dataclasses import dataclass
from typing import Any

from sqlalchemy import and_, case, delete, func, select, update
from sqlalchemy.orm import Session

from liftsim.db.fair_share import next_job
from liftsim.db.models import Job, Result, utcnow
from liftsim.db.status import ACTIVE_STATUSES, TERMINAL_STATUSES, JobKind, JobStatus
from liftsim.problem.structure import structure_key


class JobNotFound(LookupError):
    pass


class JobFinished(RuntimeError):
    """Raised when cancelling a job that already ended (the API answers 409)."""

    def __init__(self, job_id: str, status: str):
        super().__init__(f"job {job_id} already {status}")
        self.status = status


class IdempotencyConflict(ValueError):
    """Same Idempotency-Key, different task (the API answers 422)."""


class QueueFull(RuntimeError):
    """The owner already has `n_queued` queued jobs, the cap (the API answers 429)."""

    def __init__(self, n_queued: int, limit: int):
        super().__init__(f"{n_queued} jobs already queued for this user (limit {limit})")
        self.n_queued, self.limit = n_queued, limit


@dataclass(frozen=True)
class Claim:
    job_id: str
    token: int  # == jobs.attempts at claim time
    task: dict[str, Any]
    structure_key: str
    kind: str = JobKind.solve


def canonical_json(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def task_hash(task: dict[str, Any]) -> str:
    return hashlib.sha256(canonical_json(task).encode()).hexdigest()


# ---------------------------------------------------------------- submit / read


def lock_owner(session: Session, owner: str) -> None:
    """Serialise this transaction's submissions with every other one of `owner` until it ends.

    PostgreSQL runs READ COMMITTED: without this, two transactions both count 199 queued jobs
    (or both find no job with a key) and both insert. A transaction-scoped advisory lock on the
    owner makes count-then-insert atomic per owner. SQLite needs nothing: write transactions
    begin IMMEDIATE (db/engine.py), so they are serialised already."""
    if session.get_bind().dialect.name == "postgresql":
        session.execute(select(func.pg_advisory_xact_lock(func.hashtextextended("liftsim.owner:" + owner, 0))))


def queued_count(session: Session, owner: str) -> int:
    return session.scalar(select(func.count()).select_from(Job).where(Job.owner == owner, Job.status == JobStatus.queued))


def find_idempotent(session: Session, owner: str, idempotency_key: str | None, task: dict[str, Any]) -> Job | None:
    """The idempotency rule: the job `owner` created earlier with this key and the same task,
    None for a key not used yet (or no key), IdempotencyConflict for the same key with another task."""
    if idempotency_key is None:
        return None
    existing = session.scalar(select(Job).where(Job.owner == owner, Job.idempotency_key == idempotency_key))
    if existing is not None and existing.task_hash != task_hash(task):
        raise IdempotencyConflict("Idempotency-Key was already used with a different task")
    return existing


def enqueue(
    session: Session,
    task: dict[str, Any],
    owner: str,
    sweep_id: str | None = None,
    idempotency_key: str | None = None,
    max_attempts: int = 3,
    max_queued: int | None = None,
    kind: str = JobKind.solve,
    calibration_id: str | None = None,
    solver_structure: str | None = None,
    parent_id: str | None = None,
) -> tuple[Job, bool]:
    """Insert a queued job for an already normalised `task` (or, for another `kind`, its
    payload, with the structure key of the solver it needs: `solver_structure`). Returns (job, created).

    With an `idempotency_key` already used by `owner`: the same task returns the existing job
    (created=False); another task raises IdempotencyConflict. With `max_queued`, a new job
    beyond that many queued ones of `owner` raises QueueFull (a replay is still answered).
    Look-up, count and insert hold the owner's lock (`lock_owner`). The caller commits."""
    lock_owner(session, owner)
    existing = find_idempotent(session, owner, idempotency_key, task)
    if existing is not None:
        return existing, False
    if max_queued is not None:
        n_queued = queued_count(session, owner)
        if n_queued >= max_queued:
            raise QueueFull(n_queued, max_queued)
    job = Job(
        id=str(uuid.uuid4()),
        owner=owner,
        status=JobStatus.queued,
        task=task,
        task_hash=task_hash(task),
        structure_key=structure_key(task) if solver_structure is None else solver_structure,
        idempotency_key=idempotency_key,
        attempts=0,
        max_attempts=max_attempts,
        created_at=utcnow(),
        sweep_id=sweep_id,
        kind=kind,
        calibration_id=calibration_id,
        parent_id=parent_id,
    )
    session.add(job)
    session.flush()
    return job, True


def get_job(session: Session, job_id: str, owner: str | None = None) -> Job:
    """The task solve, or JobNotFound (also when it belongs to another owner; a calibration's
    jobs are read through db/calibrations.py)."""
    stmt = select(Job).where(Job.id == job_id, Job.kind == JobKind.solve)
    if owner is not None:
        stmt = stmt.where(Job.owner == owner)
    job = session.scalar(stmt)
    if job is None:
        raise JobNotFound(job_id)
    return job


def get_result(session: Session, job_id: str) -> Result | None:
    return session.get(Result, job_id)


# ---------------------------------------------------------------- worker side


def claim(session: Session, worker_id: str, lease_seconds: float, prefer_structure: str | None = None,
          drivers: bool = True) -> Claim | None:
    """Take the next claimable job (db/fair_share.py: a fair share per owner) in one statement.
    `drivers=False`: no calibration driver (a worker that drives one claims only solves).

    Expired leases without attempts left are failed first. The caller commits at once."""
    now = utcnow()
    session.execute(
        update(Job)
        .where(Job.status == JobStatus.running, Job.lease_expires_at < now, Job.attempts >= Job.max_attempts)
        .values(
            status=JobStatus.failed,
            finished_at=now,
            lease_owner=None,
            lease_expires_at=None,
            error=func.coalesce(Job.error + "; ", "") + "worker lost (lease expired) on the last allowed attempt",
        )
        .execution_options(synchronize_session=False)
    )
    pick = next_job(now, prefer_structure, drivers)
    row = session.execute(
        update(Job)
        .where(Job.id == pick.scalar_subquery())
        .values(
            status=JobStatus.running,
            attempts=Job.attempts + 1,
            lease_owner=worker_id,
            lease_expires_at=now + dt.timedelta(seconds=lease_seconds),
            # `now` was read before this statement; a job committed in between was stamped later
            started_at=func.coalesce(Job.started_at, case((Job.created_at > now, Job.created_at), else_=now)),
            progress=None,
        )
        .returning(Job.id, Job.attempts, Job.task, Job.structure_key, Job.kind)
        .execution_options(synchronize_session=False)
    ).first()
    if row is None:
        return None
    return Claim(job_id=row[0], token=row[1], task=row[2], structure_key=row[3], kind=row[4])


def _fenced(job_id: str, token: int):
    return and_(Job.id == job_id, Job.attempts == token, Job.status == JobStatus.running)


def heartbeat(session: Session, job_id: str, token: int, lease_seconds: float, progress: dict | None = None) -> bool:
    """Renew the lease (and store progress). False: the lease is lost or the job was cancelled."""
    values: dict[str, Any] = {"lease_expires_at": utcnow() + dt.timedelta(seconds=lease_seconds)}
    if progress is not None:
        values["progress"] = progress
    res = session.execute(update(Job).where(_fenced(job_id, token)).values(**values).execution_options(synchronize_session=False))
    return res.rowcount == 1


def complete(session: Session, job_id: str, token: int, result_json: str, scene: bytes | None) -> bool:
    """Mark succeeded and store the result, only if `token` still holds the lease."""
    now = utcnow()
    res = session.execute(
        update(Job)
        .where(_fenced(job_id, token))
        .values(status=JobStatus.succeeded, finished_at=now, lease_owner=None, lease_expires_at=None, error=None)
        .execution_options(synchronize_session=False)
    )
    if res.rowcount != 1:
        return False
    etag = '"' + hashlib.sha256(result_json.encode()).hexdigest() + '"'
    session.execute(delete(Result).where(Result.job_id == job_id))  # none can exist; keeps "one result" explicit
    session.add(Result(job_id=job_id, result_json=result_json, etag=etag, scene=scene, created_at=now))
    session.flush()
    return True


def fail(session: Session, job_id: str, token: int, reason: str, retry: bool = False,
         result_json: str | None = None) -> str | None:
    """Record a failed attempt. With `retry` and attempts left the job is queued again.
    `result_json`: the result of a solve that ended "impossible" or "not_found" (solver.outcome),
    stored with the failed job (GET /jobs/{id}/result serves it). Returns the new status, or
    None if `token` no longer holds the lease."""
    job = session.scalar(select(Job).where(_fenced(job_id, token)))
    if job is None:
        return None
    now = utcnow()
    status = JobStatus.queued if retry and job.attempts < job.max_attempts else JobStatus.failed
    session.execute(
        update(Job)
        .where(_fenced(job_id, token))
        .values(
            status=status,
            error=reason,
            lease_owner=None,
            lease_expires_at=None,
            finished_at=now if status == JobStatus.failed else None,
        )
        .execution_options(synchronize_session=False)
    )
    if result_json is not None and status == JobStatus.failed:
        etag = '"' + hashlib.sha256(result_json.encode()).hexdigest() + '"'
        session.execute(delete(Result).where(Result.job_id == job_id))
        session.add(Result(job_id=job_id, result_json=result_json, etag=etag, scene=None, created_at=now))
        session.flush()
    return status


def release(session: Session, job_id: str, token: int, reason: str = "handed back by a stopping worker") -> bool:
    """Hand a running job back to the queue (worker shutdown). The attempt is not counted
    against the job: max_attempts grows by one, so the fencing token still only increases."""
    res = session.execute(
        update(Job)
        .where(_fenced(job_id, token))
        .values(status=JobStatus.queued, lease_owner=None, lease_expires_at=None, max_attempts=Job.max_attempts + 1, error=reason)
        .execution_options(synchronize_session=False)
    )
    return res.rowcount == 1


# ---------------------------------------------------------------- user side


def cancel_calibration(session: Session, calibration_id: str) -> int:
    """Cancel every queued or running job of a calibration (its driver and its inner solves);
    running ones stop at their next heartbeat. Returns how many were cancelled."""
    res = session.execute(
        update(Job)
        .where(Job.calibration_id == calibration_id, Job.status.in_(ACTIVE_STATUSES))
        .values(status=JobStatus.cancelled, finished_at=utcnow(), lease_owner=None, lease_expires_at=None, error="cancelled by user")
        .execution_options(synchronize_session=False)
    )
    return res.rowcount


def cancel_redesign(session: Session, driver_id: str, parent_id: str) -> bool:
    """Cancel a queued or running redesign driver and its queued solves (a running solve ends on
    its own); False when the driver had already ended."""
    res = session.execute(
        update(Job)
        .where(Job.id == driver_id, Job.kind == JobKind.redesign, Job.status.in_(ACTIVE_STATUSES))
        .values(status=JobStatus.cancelled, finished_at=utcnow(), lease_owner=None, lease_expires_at=None,
                error="cancelled by user")
        .execution_options(synchronize_session=False)
    )
    cancel_redesign_solves(session, parent_id)
    return res.rowcount == 1


def cancel_redesign_solves(session: Session, parent_id: str) -> int:
    """Cancel the queued solves (search and suggestions) of a stopped redesign of `parent_id`:
    no driver waits for them any more. Returns how many were cancelled."""
    res = session.execute(
        update(Job)
        .where(Job.parent_id == parent_id, Job.status == JobStatus.queued,
               Job.kind.in_((JobKind.redesign_trial.value, JobKind.solve.value)))
        .values(status=JobStatus.cancelled, finished_at=utcnow(), error="the redesign that needed it stopped")
        .execution_options(synchronize_session=False)
    )
    return res.rowcount


def cancel(session: Session, job_id: str, owner: str | None = None) -> Job:
    """Cancel a queued or running job; JobFinished if it already ended, JobNotFound if unknown."""
    job = get_job(session, job_id, owner)
    if job.status in TERMINAL_STATUSES:
        raise JobFinished(job_id, job.status)
    res = session.execute(
        update(Job)
        .where(Job.id == job_id, Job.status.in_(ACTIVE_STATUSES))
        .values(status=JobStatus.cancelled, finished_at=utcnow(), lease_owner=None, lease_expires_at=None, error="cancelled by user")
        .execution_options(synchronize_session=False)
    )
    session.refresh(job)
    if res.rowcount != 1:
        raise JobFinished(job_id, job.status)
    return job


def _unlink_suggestions(session: Session, owner: str, ids: list[str]) -> None:
    """A redesign's suggestion deleted on its own: the redesigned job's result and its redesign's
    keep the suggestion with `job` null (as the CLI's are), so no link leads to a deleted job."""
    gone = set(ids)
    children = session.execute(select(Job.id, Job.parent_id).where(Job.id.in_(ids), Job.parent_id.is_not(None))).all()
    by_parent: dict[str, set[str]] = {}
    for child, parent in children:
        if parent not in gone:
            by_parent.setdefault(parent, set()).add(child)
    for parent, unlinked in by_parent.items():
        drivers = session.scalars(select(Job.id).where(Job.parent_id == parent, Job.owner == owner,
                                                       Job.kind == JobKind.redesign))
        for holder, key in [(parent, "analysis"), *((d, "suggestions") for d in drivers)]:
            text = session.scalar(select(Result.result_json).where(Result.job_id == holder))
            if text is None:
                continue
            data = json.loads(text)
            items = (data.get("analysis") or {}).get("redesign") if key == "analysis" else data.get("suggestions")
            hit = [it for it in items or [] if isinstance(it, dict) and it.get("job") in unlinked]
            if not hit:
                continue
            for it in hit:
                it["job"] = None
            text = json.dumps(data, separators=(",", ":"), allow_nan=False)
            etag = '"' + hashlib.sha256(text.encode()).hexdigest() + '"'
            session.execute(update(Result).where(Result.job_id == holder).values(result_json=text, etag=etag)
                            .execution_options(synchronize_session=False))


def delete_jobs(session: Session, owner: str, *, job_ids: list[str] | None = None, sweep_id: str | None = None,
                calibration_id: str | None = None) -> int:
    """Remove `owner`'s jobs (by id, or every job of a sweep or of a calibration) with their results and scenes;
    returns how many jobs went. A running job goes too, without being cancelled first: its
    worker's next fenced write (the heartbeat) matches no row, so it stops the solve, and no
    result it computes can be stored (`complete` updates no row, so inserts none)."""
    if sum(x is not None for x in (job_ids, sweep_id, calibration_id)) != 1:
        raise ValueError("give one of job_ids, sweep_id, calibration_id")
    jobs = select(Job.id).where(Job.owner == owner)
    if job_ids is not None:
        jobs = jobs.where(Job.id.in_(job_ids), Job.kind == JobKind.solve)
    else:
        jobs = jobs.where(Job.sweep_id == sweep_id) if sweep_id is not None else jobs.where(Job.calibration_id == calibration_id)
    ids = list(session.scalars(jobs))
    if not ids:
        return 0
    # a redesign's jobs (its driver, search solves and suggestions' solves) go with the job redesigned
    ids += list(session.scalars(select(Job.id).where(Job.parent_id.in_(ids), Job.owner == owner)))
    _unlink_suggestions(session, owner, ids)
    session.execute(delete(Result).where(Result.job_id.in_(ids)).execution_options(synchronize_session=False))
    res = session.execute(delete(Job).where(Job.id.in_(ids), Job.owner == owner).execution_options(synchronize_session=False))
    return res.rowcount
