"""A redesign's driver, run by a worker like any job it claims (jobs.kind "redesign").

The driver is liftsim/redesign.py's search, here in the worker's own process (it needs no
solver): every solve the search asks for is a job on the one queue (db/redesigns.py), so each
runs in a solver child under the worker's wall-time limit (`solve_wall_time_s`), and the search
runs at most the solves the redesign declared (liftsim.redesign.planned_solves), which the
owner's solve budget counted when it was asked for (db/quotas.py). A search solve (kind
"redesign_trial") is warm-started from the redesigned job's solution, which its worker reads from
the database (worker/main.py); a suggestion's cold solve is a "solve" job, with its own result
and scene, that the user opens like any other: that job's id is the suggestion's `job`.

While it waits for a solve its worker solves jobs itself (every kind but another driver), as a
calibration's driver does (worker/calibration.py), so one worker alone finishes a redesign. Its
lease is renewed on every turn of its worker's loop, with the progress {phase, solves_done,
solves_max, lever, elapsed_s}. A worker that dies loses the lease; the driver is claimed again
and replays its search from the solves already stored. Cancelled or deleted: the next heartbeat
says so, the driver stops and its queued solves are cancelled. On success the suggestions are
written into the redesigned job's result (analysis.redesign, analysis.redesign_text) and the
search solves are deleted (the suggestions' jobs stay).
"""

from __future__ import annotations

import logging
import time

from liftsim.db import queue, redesigns
from liftsim.db.status import JobKind, JobStatus
from liftsim.problem.errors import SolveFailed
from liftsim.problem.structure import structure_key
from liftsim.problem.task import normalise_task
from liftsim.redesign import attach, redesign, sentence
from liftsim.worker.child import to_json
from liftsim.worker.driver import LeasedDriver, Stopped

log = logging.getLogger("liftsim.worker")


class RedesignDriver(LeasedDriver):
    def __init__(self, worker, claim: queue.Claim):
        super().__init__(worker, claim)
        self.parent_id: str = self.spec["job_id"]
        self.t0 = time.monotonic()

    def run(self) -> str:
        log.info("worker %s: redesign of %s (job %s attempt %d)", self.w.worker_id, self.parent_id, self.job, self.token)
        self.w.on_tick = self._tick
        try:
            loaded = self.w._db(redesigns.parent, self.parent_id)
            if loaded is None:
                return self.w._finish_fail(self.job, self.token, f"job {self.parent_id} was deleted")
            self.owner, task, result = loaded
            self.pending = {"phase": "redesign", "solves_done": 0, "solves_max": self.spec["planned_solves"],
                            "lever": None, "elapsed_s": 0.0}
            self._tick(force=True)
            items = redesign(task, result, self._search_solve, progress=self._progress,
                             levers=tuple(self.spec["levers"]), confirm=self._confirm)
        except Stopped as exc:
            log.info("worker %s: redesign %s %s", self.w.worker_id, self.job, exc.outcome)
            if exc.outcome == "abandoned":
                self.w._db_quiet(queue.cancel_redesign_solves, self.parent_id)
            return exc.outcome
        except Exception as exc:  # e.g. the database gone for longer than _db retries: tried again (replayed)
            log.exception("worker %s: redesign %s failed", self.w.worker_id, self.job)
            return self.w._finish_fail(self.job, self.token, f"redesign error {type(exc).__name__}: {exc}", retry=True)
        finally:
            self.w.on_tick = None
        self._tick(force=True)
        suggestions = [{k: it[k] for k in ("field", "value", "level", "target", "job", "solves", "exact")} for it in items]
        text = sentence(items, task)
        out = {"job_id": self.parent_id, "suggestions": suggestions, "text": text,
               "levers": self.spec["levers"], "wall_time_s": time.monotonic() - self.t0}
        if result is not None:
            self.w._db_quiet(redesigns.attach, self.parent_id, attach(result, items), to_json)
        outcome = self.w._finish_ok(self.job, self.token, to_json(out), None)
        if outcome == JobStatus.succeeded:
            self.w._db_quiet(redesigns.drop_trials, self.parent_id)
        return outcome

    # ------------------------------------------------------------ one solve of the search
    def _search_solve(self, task: dict, warm: dict | None):
        """A search solve, warm-started from the redesigned job's solution when it has one."""
        task = normalise_task(task)
        payload = {"task": task, "warm_job": self.parent_id if warm is not None else None}
        return self._await(JobKind.redesign_trial, payload, task), None

    def _confirm(self, task: dict, _warm: None):
        """A suggestion's cold solve: a job of its own (its id is the suggestion's `job`)."""
        task = normalise_task(task)
        job_id = self._child(JobKind.solve, task, task)
        return self._result(job_id), job_id

    def _await(self, kind: str, payload: dict, task: dict) -> dict:
        return self._result(self._child(kind, payload, task))

    def _child(self, kind: str, payload: dict, task: dict) -> str:
        self._check()
        return self.w._db(redesigns.child_job, self.owner, self.parent_id, kind, payload, structure_key(task),
                          self.s.max_attempts)

    def _result(self, job_id: str) -> dict:
        """The job's result once it has ended; SolveFailed when it found no motion."""
        status, error, result = self._wait_for(lambda: self.w._db(redesigns.outcome, job_id))
        if status == JobStatus.succeeded and result is not None:
            return result
        if status in (JobStatus.cancelled, "deleted"):
            self._tick(force=True)
            raise Stopped("abandoned" if self.lost else f"stopped: a solve of the redesign was {status}")
        raise SolveFailed(error or f"solve {status}", result)

    # ------------------------------------------------------------ lease, progress, stop
    def _progress(self, done: int, planned: int, field: str) -> None:
        self.pending = {"phase": "redesign", "solves_done": done, "solves_max": planned, "lever": field,
                        "elapsed_s": time.monotonic() - self.t0}
        self._tick()
