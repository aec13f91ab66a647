"""GET /api/v1/jobs/{id}/events: Server-Sent Events (progress and status) until the job ends.
(`event_stream` also serves a calibration's, routes_calibrations.py: its driver job's changes.)

A StreamingResponse fed by the process's one change feed (api/feed.py: a single poller for
all open streams); every API process can serve any stream, so it scales out with the API (no
broker). Events:
  event: status    data: the job (as GET /jobs/{id})      (on every status change, and first)
  event: progress  data: {iteration, objective, inf_pr}    (when the stored progress changes)
The stream closes after the terminal status event. Comment lines keep idle proxies open.
A user may hold `max_streams_per_user` streams open per API process; one more answers 429.
"""

from __future__ import annotations

import json
import time
import weakref
from typing import Callable

from fastapi import APIRouter, Request
from fastapi.responses import StreamingResponse
from starlette.concurrency import run_in_threadpool

from liftsim.api.deps import OwnerDep, SettingsDep
from liftsim.api.errors import ProblemError, problem_responses
from liftsim.api.feed import GONE
from liftsim.api.schemas import job_view
from liftsim.db import queue
from liftsim.db.engine import read_session
from liftsim.db.status import TERMINAL_STATUSES

router = APIRouter(tags=["jobs"])

KEEPALIVE_S = 15.0
DISCONNECT_CHECK_S = 1.0  # how soon a closed connection frees its stream slot


def _snapshot(url: str, job_id: str, owner: str, keys) -> dict | None:
    with read_session(url) as session:
        try:
            job = queue.get_job(session, job_id, owner)
        except queue.JobNotFound:
            return None
        return job_view(session, keys, job).model_dump(mode="json")


def _sse(event: str, data: dict, event_id: int) -> bytes:
    return f"id: {event_id}\nevent: {event}\ndata: {json.dumps(data, separators=(',', ':'))}\n\n".encode()


@router.get(
    "/jobs/{job_id}/events",
    summary="Live progress and status as Server-Sent Events",
    responses={200: {"description": "text/event-stream of `status` and `progress` events",
                     "content": {"text/event-stream": {"schema": {"type": "string"}}}},
               **problem_responses(401, 404, 429)},
)
async def job_events(job_id: str, request: Request, owner: OwnerDep, settings: SettingsDep):
    keys = request.app.state.keys

    def load():
        snap = _snapshot(settings.database_url, job_id, owner, keys)
        return None if snap is None else (job_id, snap)

    return await event_stream(request, owner, settings, load, f"no job {job_id}")


async def event_stream(request: Request, owner: str, settings, load: Callable[[], tuple[str, dict] | None],
                       not_found: str) -> StreamingResponse:
    """The stream of one job's changes: `load()` gives (the job id to watch, the snapshot sent as
    the `status` event), or None when it is gone (404 `not_found` at first, the end later)."""
    feed, slots = request.app.state.feed, request.app.state.stream_slots
    if not slots.acquire(owner):
        raise ProblemError(429, f"{slots.max_per_owner} event streams already open for this user "
                                f"(limit {settings.max_streams_per_user})",
                           headers={"Retry-After": str(settings.retry_after_s)}, limit="max_streams_per_user")
    released = False

    def release() -> None:
        nonlocal released
        if not released:
            released = True
            slots.release(owner)

    try:
        loaded = await run_in_threadpool(load)
    except BaseException:
        release()
        raise
    if loaded is None:
        release()
        raise ProblemError(404, not_found)
    job_id, first = loaded

    async def stream():
        sub = feed.subscribe(job_id)
        try:
            event_id = 0
            last_status = last_progress = None
            snap, progress = first, first["progress"]
            last_sent = time.monotonic()
            while True:
                if progress is not None and progress != last_progress:
                    event_id += 1
                    last_progress = progress
                    yield _sse("progress", progress, event_id)
                    last_sent = time.monotonic()
                if snap is not None and snap["status"] != last_status:
                    event_id += 1
                    last_status = snap["status"]
                    yield _sse("status", snap, event_id)
                    last_sent = time.monotonic()
                    if last_status in TERMINAL_STATUSES:
                        return
                snap = None
                state = await sub.next(DISCONNECT_CHECK_S)
                if await request.is_disconnected():
                    return
                if state is None:
                    if time.monotonic() - last_sent > KEEPALIVE_S:
                        yield b": keep-alive\n\n"
                        last_sent = time.monotonic()
                    continue
                status, progress = state
                if status == GONE[0]:  # deleted under us
                    return
                if status != last_status:  # the full job only on a status change
                    loaded = await run_in_threadpool(load)
                    if loaded is None:
                        return
                    snap = loaded[1]
        finally:
            sub.close()
            release()

    body = stream()
    weakref.finalize(body, release)  # a stream never started (client gone first) frees its slot too
    return StreamingResponse(body, media_type="text/event-stream",
                             headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})
