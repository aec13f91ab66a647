"""Event streams against a live API: a per-user cap on open streams, and one change feed per
process (the database load of N open streams does not grow with N).

No worker runs: every job stays `queued`, so each stream stays open (keep-alives only) for as
long as the test holds it.
"""

from __future__ import annotations

import asyncio
import time

import pytest
from _live import live_service, open_event_streams

from liftsim.problem.task import SEED_TASK

pytestmark = [pytest.mark.slow]
ALICE, BOB = "alice-key-0123456789", "bob-key-0123456789ab"
KEYS = f"alice:{ALICE},bob:{BOB}"


def _submit(svc, key: str, n: int) -> list[str]:
    with svc.client(key) as c:
        return [c.post("/api/v1/jobs", json={**SEED_TASK, "name": f"s{i}"}).raise_for_status().json()["id"]
                for i in range(n)]




def test_stream_cap_per_user_answers_429() -> None:
    """The default cap is 300 open streams per user: the 301st gets 429; another user is not
    affected; closing a stream frees its slot."""
    with live_service(None, n_workers=0, api_keys=KEYS) as svc:
        jobs_a = _submit(svc, ALICE, 3)
        job_b = _submit(svc, BOB, 1)[0]

        async def scenario():
            ids = [jobs_a[i % 3] for i in range(300)]
            async with open_event_streams(svc.base_url, ALICE, ids) as (http, responses):
                assert [r.status_code for r in responses] == [200] * 300
                async with http.stream("GET", f"/api/v1/jobs/{jobs_a[0]}/events") as over:
                    assert over.status_code == 429  # (a 200 here is a stream: not read)
                    await over.aread()
                assert over.headers["content-type"].startswith("application/problem+json")
                assert over.json()["limit"] == "max_streams_per_user" and over.headers["Retry-After"]
                async with open_event_streams(svc.base_url, BOB, [job_b]) as (_, other):
                    assert other[0].status_code == 200
                await responses[0].aclose()
                deadline = time.monotonic() + 10
                while True:  # the server notices the closed connection within a second or so
                    async with http.stream("GET", f"/api/v1/jobs/{jobs_a[0]}/events") as again:
                        if again.status_code == 200:
                            break
                    assert time.monotonic() < deadline, "a closed stream's slot was never freed"
                    await asyncio.sleep(0.2)

        asyncio.run(asyncio.wait_for(scenario(), 120))


def test_open_streams_share_one_change_feed(sqlite_url: str) -> None:
    """100 subscribers on 100 jobs: the feed runs one query per poll for all of them (not one
    per stream), and pushes each job's state to its subscribers only."""
    from sqlalchemy import event

    from liftsim.api.feed import ChangeFeed
    from liftsim.db import queue
    from liftsim.db.engine import get_engine, write_session
    from liftsim.db.migrate import upgrade
    from liftsim.problem.task import normalise_task

    upgrade(sqlite_url)
    with write_session(sqlite_url) as s:
        ids = [queue.enqueue(s, normalise_task({**SEED_TASK, "name": f"j{i}"}), "alice")[0].id for i in range(100)]
    statements: list[str] = []
    event.listen(get_engine(sqlite_url), "before_cursor_execute", lambda *a: statements.append(a[2]))

    async def scenario() -> tuple[int, list]:
        feed = ChangeFeed(sqlite_url, interval_s=0.05)
        subs = [feed.subscribe(job_id) for job_id in ids]
        firsts = await asyncio.gather(*(sub.next(5.0) for sub in subs))
        await asyncio.sleep(0.5)
        poller = feed._task
        for sub in subs:
            sub.close()
        # the poller ends once nothing is watched; a poll in flight at the close is counted first
        await asyncio.wait_for(poller, 5.0)
        return feed.polls, firsts, feed

    polls, firsts, feed = asyncio.run(scenario())
    assert firsts == [("queued", None)] * 100
    selects = [s for s in statements if s.lstrip().upper().startswith("SELECT")]
    assert polls >= 5 and len(selects) == polls, (polls, len(selects))
    assert feed._task is None and not feed._subs  # the poller stops when nothing is watched
