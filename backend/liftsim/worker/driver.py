"""What the worker's two drivers share (worker/calibration.py, worker/redesign.py): a job that
queues other jobs and waits for them while it holds its own lease.

While it waits, its worker solves jobs itself (every kind but another driver), so one worker
alone finishes the driver's work. The driver's lease is renewed on every turn (`tick`), with its
newest progress; a lost lease, or the worker stopping, ends the driver with `Stopped`.
"""

from __future__ import annotations

import time
from typing import Any, Callable, TypeVar

from liftsim.db import queue

WAIT_POLL_S = 0.1  # between looks at the awaited jobs when there is nothing to solve meanwhile

T = TypeVar("T")


class Stopped(Exception):
    """The driver stops without a result: `outcome` is what run_claim reports."""

    def __init__(self, outcome: str):
        super().__init__(outcome)
        self.outcome = outcome


class LeasedDriver:
    """The lease, the progress and the stop of a driver claimed by `worker`."""

    def __init__(self, worker, claim: queue.Claim):
        self.w, self.s = worker, worker.settings
        self.job, self.token = claim.job_id, claim.token
        self.spec: dict[str, Any] = claim.task
        self.pending: dict | None = None
        self.last_hb = self.last_progress = time.monotonic()
        self.lost = False

    def _wait_for(self, ended: Callable[[], T | None]) -> T:
        """`ended()` once it is not None; meanwhile this worker solves other jobs, or ticks and sleeps."""
        while True:
            self._check()
            out = ended()
            if out is not None:
                return out
            claim = self.w._claim(drivers=False)
            if claim is not None:
                self.w.run_job(claim)
            else:
                self._tick()
                time.sleep(WAIT_POLL_S)

    def _tick(self, force: bool = False) -> None:
        """Renew the driver's lease (with the newest progress) when due; notes a lost lease."""
        now = time.monotonic()
        due_progress = self.pending is not None and now - self.last_progress >= self.s.progress_min_interval_s
        if not (force or due_progress or now - self.last_hb >= self.s.heartbeat_seconds):
            return
        ok = self.w._db_quiet(queue.heartbeat, self.job, self.token, self.s.lease_seconds,
                              self.pending if due_progress or force else None)
        if ok is False:  # cancelled, deleted, or another worker holds the driver now
            self.lost = True
        elif ok:
            self.last_hb = now
            if self.pending is not None and (due_progress or force):
                self.last_progress, self.pending = now, None

    def _check(self) -> None:
        if self.lost:
            raise Stopped("abandoned")
        if self.w.abort or self.w.stop_requested_at is not None:
            self._tick(force=True)  # the progress so far stays readable while it waits
            self.w._db_quiet(queue.release, self.job, self.token, persist=not self.w.abort)
            raise Stopped("released")
