"""Claims share the workers between users (db/fair_share.py) on SQLite and PostgreSQL alike.

Before, a claim took the oldest job of anyone: a user who queued 40 jobs held up another
user's single job until all 40 had started.
"""

from __future__ import annotations

import threading
from collections import Counter

from sqlalchemy import select

from liftsim.db import queue
from liftsim.db.engine import read_session, write_session
from liftsim.db.models import Job
from liftsim.problem.task import SEED_TASK, normalise_task

TASK = normalise_task(SEED_TASK)


def _enqueue_many(url: str, owner: str, n: int) -> list[str]:
    with write_session(url) as s:
        return [queue.enqueue(s, TASK, owner)[0].id for _ in range(n)]


def _claim(url: str, worker: str = "w1") -> queue.Claim | None:
    with write_session(url) as s:
        return queue.claim(s, worker, 30.0)


def _complete(url: str, c: queue.Claim) -> None:
    with write_session(url) as s:
        assert queue.complete(s, c.job_id, c.token, "{}", None)


def _owner(url: str, job_id: str) -> str:
    with read_session(url) as s:
        return s.scalar(select(Job.owner).where(Job.id == job_id))


def test_one_worker_serves_the_second_user_at_its_second_claim(db_url):
    a_jobs = _enqueue_many(db_url, "alice", 40)
    (b_job,) = _enqueue_many(db_url, "bob", 1)
    order = []
    while (c := _claim(db_url)) is not None:  # one worker: claim, finish, claim again
        order.append(c.job_id)
        _complete(db_url, c)
    assert sorted(order) == sorted(a_jobs + [b_job])  # every job once
    assert order.index(b_job) == 1, f"bob's job was claimed after {order.index(b_job)} of alice's"
    assert [j for j in order if j != b_job] == a_jobs  # each user's own jobs stay oldest first


def test_running_jobs_count_against_their_owner(db_url):
    """Several workers, nothing finished yet: the owner with fewer running jobs goes first."""
    _enqueue_many(db_url, "alice", 40)
    (b_job,) = _enqueue_many(db_url, "bob", 1)
    first, second = _claim(db_url, "w1"), _claim(db_url, "w2")
    assert _owner(db_url, first.job_id) == "alice" and second.job_id == b_job


def test_owners_take_turns(db_url):
    for owner in ("alice", "bob", "carol"):
        _enqueue_many(db_url, owner, 3)
    owners = []
    while (c := _claim(db_url)) is not None:
        owners.append(_owner(db_url, c.job_id))
        _complete(db_url, c)
    # alice queued first, so she is served first; then whoever was served least recently
    assert owners == ["alice", "bob", "carol"] * 3


def test_a_new_user_is_served_before_a_user_who_was_served(db_url):
    """Served least recently counts finished jobs too: bob, who already had a job run, waits
    behind carol, who never had one, though his queued job is older."""
    _enqueue_many(db_url, "bob", 1)
    _complete(db_url, _claim(db_url))
    (bob_next,) = _enqueue_many(db_url, "bob", 1)
    (carol_job,) = _enqueue_many(db_url, "carol", 1)
    assert [_claim(db_url).job_id, _claim(db_url).job_id] == [carol_job, bob_next]


def test_an_expired_lease_is_reclaimed_with_a_higher_token(db_url):
    """The fair order changes which job is picked, not the lease: a dead worker's job comes back
    (fenced by its new token) when its owner's turn comes."""
    import datetime as dt

    from sqlalchemy import update

    (a_job,) = _enqueue_many(db_url, "alice", 1)
    old = _claim(db_url, "w1")
    with write_session(db_url) as s:
        s.execute(update(Job).where(Job.id == a_job).values(lease_expires_at=dt.datetime(2000, 1, 1)))
    (b_job,) = _enqueue_many(db_url, "bob", 1)
    assert _claim(db_url, "w2").job_id == b_job  # bob never served; alice has
    new = _claim(db_url, "w3")
    assert (new.job_id, new.token) == (a_job, old.token + 1)
    with write_session(db_url) as s:
        assert not queue.heartbeat(s, a_job, old.token, 30)
        assert queue.heartbeat(s, a_job, new.token, 30)


def test_concurrent_claims_take_each_job_once(db_url):
    """Eight threads claiming at once (SKIP LOCKED on PostgreSQL, the write lock on SQLite):
    no job is claimed twice and none is left behind."""
    jobs = _enqueue_many(db_url, "alice", 15) + _enqueue_many(db_url, "bob", 15)
    claimed: list[str] = []
    errors: list[BaseException] = []
    lock = threading.Lock()

    def work(worker: str) -> None:
        try:
            while (c := _claim(db_url, worker)) is not None:
                with lock:
                    claimed.append(c.job_id)
        except BaseException as exc:  # noqa: BLE001 - reported by the assertion below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(f"w{i}",)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert Counter(claimed) == Counter(jobs)
