"""`liftsim worker`: claim a job, solve it in the child under a wall-clock limit, store the result.

Every status change goes through liftsim.db.queue with this attempt's fencing token. While a
job runs the loop wakes at least every 0.2 s to: relay throttled progress, renew the lease
(heartbeat), notice cancellation / a lost lease (heartbeat answers False -> kill the child),
and enforce the wall-time limit (kill and restart the child, job failed with the reason).
SIGTERM/SIGINT: stop claiming; finish the current job within shutdown_grace_s, else hand it
back to the queue (a second signal hands it back at once).
A calibration's driver (jobs.kind "calibration") and a redesign's (jobs.kind "redesign") run in
this process, not the child: worker/calibration.py, worker/redesign.py; while one waits for its
solves this worker solves jobs itself. A redesign's search solve is sent to the child with the
solution that warm-starts it, read here from the database.
"""

from __future__ import annotations

import logging
import os
import signal
import socket
import time
import uuid

from liftsim.db import queue, redesigns
from liftsim.db.engine import write_session
from liftsim.db.status import JobKind, JobStatus
from liftsim.settings import Settings
from liftsim.worker.messages import Failed, JobMessage, Progress, Scene, Solve, Solved
from liftsim.worker.solver_process import ChildDied, SolverProcess

log = logging.getLogger("liftsim.worker")

SCENE_TIMEOUT_S = 120.0
TICK_S = 0.2


class Worker:
    def __init__(self, settings: Settings, worker_id: str | None = None):
        self.settings = settings
        self.worker_id = worker_id or f"{socket.gethostname()}:{os.getpid()}:{uuid.uuid4().hex[:6]}"
        self.child = SolverProcess(settings.solve_function, warm_up=settings.warm_up, idle=settings.solver_idle)
        self.stop_requested_at: float | None = None
        self.abort = False
        self.jobs_done = 0
        self.on_tick = None  # called on every turn of run_job's loop (a driving calibration heartbeats)

    # ------------------------------------------------------------ lifecycle
    def _on_signal(self, signum, _frame) -> None:
        if self.stop_requested_at is None:
            self.stop_requested_at = time.monotonic()
            log.info("worker %s: signal %d, finishing the current job (then stopping)", self.worker_id, signum)
        else:
            self.abort = True
            log.info("worker %s: second signal, handing the current job back", self.worker_id)

    def run(self, max_jobs: int | None = None) -> int:
        signal.signal(signal.SIGTERM, self._on_signal)
        signal.signal(signal.SIGINT, self._on_signal)
        log.info("worker %s started (lease %gs, heartbeat %gs, wall limit %gs)", self.worker_id,
                 self.settings.lease_seconds, self.settings.heartbeat_seconds, self.settings.solve_wall_time_s)
        try:
            while self.stop_requested_at is None and (max_jobs is None or self.jobs_done < max_jobs):
                try:  # (re)start the solver child before claiming, so no lease ticks away during its start-up
                    self.child.ensure_started()
                except ChildDied as exc:
                    log.error("worker %s: %s; retrying", self.worker_id, exc)
                    self._sleep(5.0)
                    continue
                claim = self._claim()
                if claim is None:
                    self._sleep(self.settings.poll_seconds)
                    continue
                self.run_claim(claim)
                self.jobs_done += 1
        finally:
            self.child.stop()
            log.info("worker %s stopped after %d jobs", self.worker_id, self.jobs_done)
        return 0

    def _sleep(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while self.stop_requested_at is None and time.monotonic() < end:
            time.sleep(min(0.05, seconds))

    def _db(self, op, *args, attempts: int = 5, **kwargs):
        """Run one queue operation in its own short write transaction, retrying DB outages briefly."""
        delay = 0.2
        for i in range(attempts):
            try:
                with write_session(self.settings.database_url) as session:
                    return op(session, *args, **kwargs)
            except Exception as exc:  # DB restarted / locked: retry, then give up on this call
                if i == attempts - 1:
                    raise
                log.warning("worker %s: database error in %s (%s); retrying", self.worker_id, op.__name__, exc)
                time.sleep(delay)
                delay = min(delay * 2, 2.0)

    def _claim(self, drivers: bool = True) -> queue.Claim | None:
        prefer = self.child.warm_structure if self.child.alive else None
        try:
            return self._db(queue.claim, self.worker_id, self.settings.lease_seconds, prefer, drivers, attempts=1)
        except Exception as exc:
            log.warning("worker %s: claim failed (%s); will retry", self.worker_id, exc)
            return None

    # ------------------------------------------------------------ one job
    def run_claim(self, claim: queue.Claim) -> str:
        if claim.kind == JobKind.calibration:
            from liftsim.worker.calibration import CalibrationDriver

            return CalibrationDriver(self, claim).run()
        if claim.kind == JobKind.redesign:
            from liftsim.worker.redesign import RedesignDriver

            return RedesignDriver(self, claim).run()
        return self.run_job(claim)

    def run_job(self, claim: queue.Claim) -> str:
        """Solve one claimed job; returns what happened (for logs/tests)."""
        s = self.settings
        job, token = claim.job_id, claim.token
        log.info("worker %s: job %s attempt %d", self.worker_id, job, token)
        payload = claim.task
        if claim.kind == JobKind.redesign_trial:  # the warm start is the redesigned job's stored result
            warm_job = payload.get("warm_job")
            payload = {"task": payload["task"], "warm": self._db_quiet(redesigns.result_of, warm_job) if warm_job else None}
        try:
            self.child.ensure_started()
            self.child.send(Solve(job, payload, claim.kind))
        except ChildDied as exc:
            return self._finish_fail(job, token, str(exc), retry=True)
        t0 = time.monotonic()
        deadline = t0 + s.solve_wall_time_s
        last_hb = last_progress_write = t0
        pending = None
        result_json = None
        scene_deadline = None
        while True:
            if self.on_tick is not None:
                self.on_tick()
            now = time.monotonic()
            if self.abort or (self.stop_requested_at is not None and now - self.stop_requested_at > s.shutdown_grace_s):
                self.child.kill()
                self._db_quiet(queue.release, job, token, persist=not self.abort)
                log.info("worker %s: job %s handed back", self.worker_id, job)
                return "released"
            if result_json is None and now >= deadline:
                self.child.kill()
                return self._finish_fail(job, token, f"solver exceeded wall-time limit of {s.solve_wall_time_s:g} s")
            if result_json is not None and now >= scene_deadline:
                log.error("worker %s: job %s scene recording timed out; storing the result without a scene", self.worker_id, job)
                self.child.kill()
                return self._finish_ok(job, token, result_json, None)
            try:
                msg = self.child.recv(min(TICK_S, max(0.0, (deadline if result_json is None else scene_deadline) - now)))
            except ChildDied as exc:
                if result_json is not None:
                    log.error("worker %s: job %s child died while recording the scene", self.worker_id, job)
                    return self._finish_ok(job, token, result_json, None)
                return self._finish_fail(job, token, str(exc), retry=True)
            if isinstance(msg, JobMessage) and msg.job_id == job:  # a killed child's stale messages are dropped
                if isinstance(msg, Progress):
                    pending = msg.payload
                elif isinstance(msg, Failed):
                    self.child.warm_structure = claim.structure_key
                    self._flush_progress(job, token, pending)
                    return self._finish_fail(job, token, msg.reason, retry=msg.retry, result_json=msg.result_json)
                elif isinstance(msg, Solved):
                    result_json = msg.result_json
                    self.child.warm_structure = claim.structure_key
                    self._flush_progress(job, token, pending)
                    last_progress_write, pending = time.monotonic(), None
                    if not msg.scene_follows:
                        return self._finish_ok(job, token, result_json, None)
                    scene_deadline = time.monotonic() + SCENE_TIMEOUT_S
                    log.info("worker %s: job %s solved in %.2f s", self.worker_id, job, time.monotonic() - t0)
                elif isinstance(msg, Scene):
                    if msg.error:
                        log.error("worker %s: job %s has no scene: %s", self.worker_id, job, msg.error)
                    return self._finish_ok(job, token, result_json, msg.scene)
            now = time.monotonic()
            due_progress = pending is not None and now - last_progress_write >= s.progress_min_interval_s
            if due_progress or now - last_hb >= s.heartbeat_seconds:
                ok = self._db_quiet(queue.heartbeat, job, token, s.lease_seconds, pending if due_progress else None)
                if ok is False:  # cancelled, or our lease expired and another worker took it
                    self.child.kill()
                    log.info("worker %s: job %s cancelled or lease lost; solve abandoned", self.worker_id, job)
                    return "abandoned"
                if ok is True:
                    last_hb = now
                    if due_progress:
                        last_progress_write, pending = now, None

    def _flush_progress(self, job: str, token: int, pending: dict | None) -> None:
        """The solve's last progress, held back by the throttle (`progress_min_interval_s`), written
        when the solve ends: a job that ran carries its last iteration, and its event stream gives
        at least one `progress` event before the terminal status, however quick the solve."""
        if pending is not None:
            self._db_quiet(queue.heartbeat, job, token, self.settings.lease_seconds, pending)

    def _db_quiet(self, op, *args, persist: bool = False):
        """A queue op whose failure (DB outage) must not kill the worker: None when it failed.
        `persist`: keep trying for up to a lease period (a finished job's outcome is worth the
        wait; past the lease another worker may hold the job and the fencing token refuses us)."""
        give_up = time.monotonic() + (self.settings.lease_seconds if persist else 0)
        while True:
            try:
                return self._db(op, *args)
            except Exception as exc:
                if time.monotonic() >= give_up:
                    log.error("worker %s: %s failed: %s", self.worker_id, op.__name__, exc)
                    return None
                time.sleep(1.0)

    def _finish_fail(self, job: str, token: int, reason: str, retry: bool = False, result_json: str | None = None) -> str:
        status = self._db_quiet(queue.fail, job, token, reason, retry, result_json, persist=True)
        log.info("worker %s: job %s -> %s: %s", self.worker_id, job, status or "lease lost", reason)
        return status or "lost"

    def _finish_ok(self, job: str, token: int, result_json: str, scene: bytes | None) -> str:
        ok = self._db_quiet(queue.complete, job, token, result_json, scene, persist=True)
        if not ok:
            log.warning("worker %s: job %s result discarded (lease lost or cancelled)", self.worker_id, job)
            return "lost"
        log.info("worker %s: job %s succeeded", self.worker_id, job)
        return JobStatus.succeeded
