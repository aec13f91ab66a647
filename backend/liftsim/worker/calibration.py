"""A calibration's driver, run by a worker like any job it claims (jobs.kind "calibration").

The driver is calibrate/search.py's Nelder–Mead loop, here in the worker's own process (it
needs no solver). Each loss evaluation enqueues one inner-solve job per trial on the one queue
(db/calibrations.py), carrying the trial, the weights and the trial's warm start (its previous
solution), so any worker's solver child can solve it; the driver waits until they have ended.
While it waits its worker does not sit idle: it claims and solves jobs itself, through the
fair share, every kind but another driver. So one worker alone finishes a calibration (no
deadlock), and with more workers the trials of an evaluation are solved side by side. The
driver holds no solve of its own: the fair share does not count it as its owner's running job.

A trial's solves depend only on its own chain of warm starts, so the evaluations return the
errors a serial `calibrate()` computes, and the loop tries the same weights.
The driver's lease is renewed on every turn of its worker's loop, also while that worker
solves. A worker that dies loses the lease; the driver is claimed again like any job and
replays its evaluations from the inner jobs already stored (db/calibrations.py, inner_jobs),
solving only those not yet done. Once it has succeeded, its inner jobs (their payloads, warm
starts included, and results) are deleted: the driver's result keeps what is read of them. Cancelled or deleted: the next heartbeat says so and the
driver stops. SIGTERM: the driver is handed back at once (taking it up again costs little).
"""

from __future__ import annotations

import datetime as dt
import itertools
import logging
import time
from typing import Any

from pydantic import ValidationError
from sqlalchemy import select

from liftsim.calibrate.search import search
from liftsim.calibrate.trials import Trial, folds_of
from liftsim.db import calibrations, queue
from liftsim.db.models import Job, utcnow
from liftsim.db.status import JobStatus
from liftsim.measure.format import MeasuredLift
from liftsim.measure.task import ExtractionError
from liftsim.problem.structure import structure_key
from liftsim.worker.child import to_json
from liftsim.worker.driver import LeasedDriver, Stopped

log = logging.getLogger("liftsim.worker")



class CalibrationDriver(LeasedDriver):
    def __init__(self, worker, claim: queue.Claim):
        super().__init__(worker, claim)
        self.cal_id: str = self.spec["calibration_id"]
        self.done = 0
        self.evaluations_max = 0

    # ------------------------------------------------------------ the run
    def run(self) -> str:
        log.info("worker %s: calibration %s (job %s attempt %d)", self.w.worker_id, self.cal_id, self.job, self.token)
        self.w.on_tick = self._tick
        try:
            try:
                trials = self._trials()
            except calibrations.CalibrationNotFound:
                return "abandoned"
            except ValueError as exc:  # a measurement gone or unreadable: the request cannot be run
                return self.w._finish_fail(self.job, self.token, str(exc))
            result = self._calibrate(trials)
        except Stopped as exc:
            log.info("worker %s: calibration %s %s", self.w.worker_id, self.cal_id, exc.outcome)
            return exc.outcome
        except Exception as exc:  # e.g. the database gone for longer than _db retries: tried again (replayed)
            log.exception("worker %s: calibration %s failed", self.w.worker_id, self.cal_id)
            return self.w._finish_fail(self.job, self.token, f"calibration error {type(exc).__name__}: {exc}", retry=True)
        finally:
            self.w.on_tick = None
        self._tick(force=True)  # the last evaluation's progress
        result["inner_jobs"] = self.w._db(calibrations.count_inner_jobs, self.cal_id)  # made over every attempt
        outcome = self.w._finish_ok(self.job, self.token, to_json(result), None)
        if outcome == JobStatus.succeeded:  # the result holds the fit, its history and each trial's errors:
            self.w._db_quiet(calibrations.drop_inner_jobs, self.cal_id)  # the inner jobs' payloads go
        return outcome

    def _trials(self) -> list[Trial]:
        """The trials of the spec's measurements (ValueError naming one that is gone or unreadable)."""
        ids = [t["measurement_id"] for t in self.spec["trials"]]
        self.owner, rows = self.w._db(calibrations.owner_and_measurements, self.cal_id, ids)
        self.started_at = self.w._db(lambda s: s.scalar(select(Job.started_at).where(Job.id == self.job))) or utcnow()
        trials = []
        for t in self.spec["trials"]:
            row = rows.get(t["measurement_id"])
            if row is None:
                raise ValueError(f"measurement {t['measurement_id']} ({t['name']}) was deleted")
            try:
                trials.append(Trial.from_measurement(t["name"], MeasuredLift.model_validate(row.data)))
            except (ValidationError, ExtractionError, ValueError) as exc:
                raise ValueError(f"measurement {t['measurement_id']} ({t['name']}): no task: {exc}"[:500]) from None
            self._tick()  # many long recordings take a while: the lease must not run out meanwhile
        if self.lost:
            raise calibrations.CalibrationNotFound(self.cal_id)  # another worker holds it, or it is gone
        return trials

    def _calibrate(self, trials: list[Trial]) -> dict[str, Any]:
        """The fit on every trial, then (folds) each fold's fit and its held-out errors, as
        calibrate() and leave_one_out() return them."""
        t0 = time.perf_counter()
        folds = folds_of(trials) if self.spec["folds"] else None
        self.evaluations_max = self.spec["max_evals"] * (1 + (len(folds[1]) if folds else 0))
        out: dict[str, Any] = {"fit": self._search("fit", trials), "folds": None}
        if folds:
            scheme, held = folds
            out["folds"] = []
            for i, h in enumerate(held):
                label, names = f"fold {i + 1}/{len(held)}", [t.name for t in h]
                fit = self._search(label, [t for t in trials if t.name not in names])
                errors = self._evaluate(f"{label} held out", 0, h, {t.name: None for t in h}, fit["weights"], [0, 0, 0])
                out["folds"].append({"scheme": scheme, "held_out": names, "held_out_subject": h[0].subject_id,
                                     "fit": fit, "held_out_errors": errors})
        out["trials"] = [{"name": t.name, "measurement_id": s["measurement_id"], "subject": t.subject_id}
                         for t, s in zip(trials, self.spec["trials"])]
        out["wall_time_s"] = time.perf_counter() - t0
        return out

    def _search(self, phase: str, trials: list[Trial]) -> dict[str, Any]:
        chain: dict[str, dict | None] = {t.name: None for t in trials}  # each trial's warm start and default solution
        counts = [0, 0, 0]  # inner solves, cold ones, predictions that needed the walk
        evaluation = itertools.count()
        t0 = time.perf_counter()

        def evaluate(weights: dict[str, float]) -> dict[str, Any]:
            return self._evaluate(phase, next(evaluation), trials, chain, weights, counts)

        s = self.spec
        fit = search(evaluate, [t.name for t in trials], s["free"], s["fixed"], s["start_log10"], s["max_evals"],
                     progress=lambda p: self._progress(phase, p), subjects=[t.subject_id for t in trials])
        return {**fit, "inner_solves": counts[0], "cold_inner_solves": counts[1], "walked_predictions": counts[2],
                "wall_time_s": time.perf_counter() - t0}

    def _evaluate(self, phase: str, k: int, trials: list[Trial], chain: dict, weights: dict[str, float],
                  counts: list[int]) -> dict[str, Any]:
        """One loss evaluation: every trial's inner job (made, or found from an earlier attempt), awaited."""
        payloads = [{"calibration_id": self.cal_id, "phase": phase, "evaluation": k, "trial": t.as_json(),
                     "weights": weights, **(chain[t.name] or {"x_warm": None, "x_default": None})} for t in trials]
        ids = self.w._db(calibrations.inner_jobs, self.cal_id, self.owner, payloads,
                         [structure_key(t.task) for t in trials], self.s.max_attempts)
        ended = self._wait(ids)
        errors = {}
        for t, i in zip(trials, ids):
            status, error, res = ended[i]
            if res is None:  # the job failed for good (its child died on every attempt), or was cancelled
                if status != JobStatus.failed:
                    self._tick(force=True)
                    raise Stopped("abandoned" if self.lost else f"stopped: inner solve {status}")
                errors[t.name] = {"failed": True, "status": f"inner solve failed: {error}"}
                continue
            errors[t.name] = res["error"]
            chain[t.name] = {"x_warm": res["x_warm"], "x_default": res.get("x_default")}
            counts[0] += res["n_solves"]
            counts[1] += res["n_cold"]
            counts[2] += res.get("n_walks", 0)
        return errors

    def _wait(self, ids: list[str]) -> dict:
        return self._wait_for(lambda: self.w._db(calibrations.outcomes, ids))

    # ------------------------------------------------------------ lease, progress, stop
    def _progress(self, phase: str, p: dict) -> None:
        self.done += 1
        elapsed = (utcnow() - self.started_at) / dt.timedelta(seconds=1)
        self.pending = {"phase": phase, "evaluation": p["evaluation"], "max_evals": p["max_evals"],
                        "evaluations_done": self.done, "evaluations_max": self.evaluations_max,
                        "loss_deg": p["loss_deg"], "best_loss_deg": p["best_loss_deg"],
                        "best_weights": p["best_weights"], "failed": p["failed"], "elapsed_s": elapsed,
                        "eta_s": elapsed / self.done * max(0, self.evaluations_max - self.done)}
        self._tick()
