"""Refusals outside a 422 name their fields (problem/validation.py, `error_text`): a job's `error`
when the worker finds its task invalid, a measurement's `task_error`, `liftsim solve`'s stderr.

Before, the job and the measurement showed pydantic's first line, "1 validation error for Task",
naming no field (the worker's text also spanned several lines with pydantic's help links)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pydantic import ValidationError

from liftsim.problem.task import SEED_TASK, parse_task
from liftsim.problem.validation import error_text

STOOP1 = Path(__file__).resolve().parents[2] / "bench" / "data" / "millard2017" / "stoop1.json"


def _invalid(task: dict) -> ValidationError:
    with pytest.raises(ValidationError) as exc:
        parse_task(task)
    return exc.value


def test_each_bad_field_is_named_with_its_reason_on_one_line():
    task = {**SEED_TASK, "duration": 12.0, "start": {"x": 0.49, "y": 1e308}}
    text = error_text(_invalid(task), task)
    assert text == ("start.y: Input should be less than or equal to 3; "
                    "duration: Input should be less than or equal to 10")


def test_without_the_input_union_tags_are_left_out_of_the_path():
    task = {**SEED_TASK, "subject": {"stature_m": 9.0, "mass_kg": 70.0}}
    text = error_text(_invalid(task))
    assert "subject.stature_m: Input should be less than or equal to 2.2" in text
    assert "ScaledSubject" not in text and "validation error" not in text and "\n" not in text


def test_a_job_whose_stored_task_is_invalid_fails_naming_the_field():
    """The worker's child (worker/child.py) re-validates the stored task; a task stored under
    older bounds fails with the field, not pydantic's multi-line text."""
    from liftsim.worker.child import _solve_one
    from liftsim.worker.messages import Failed

    class Pipe:
        def __init__(self):
            self.sent = []

        def send(self, msg):
            self.sent.append(msg)

    pipe = Pipe()
    _solve_one(pipe, lambda task, progress: parse_task(task), "job-1", {**SEED_TASK, "box": {**SEED_TASK["box"], "mass": 99.0}})
    (msg,) = pipe.sent
    assert isinstance(msg, Failed) and not msg.retry
    assert msg.reason == "invalid task: box.mass: Input should be less than or equal to 60"


def test_a_measurements_task_error_names_the_field(client):
    """A lift slowed tenfold: its 12.8 s lift phase is longer than a task's duration may be."""
    d = json.loads(STOOP1.read_text())
    d["t_s"] = [10 * t for t in d["t_s"]]
    r = client.post("/api/v1/measurements", json=d)
    assert r.status_code == 201, r.text
    assert r.json()["task"] is None
    assert r.json()["task_error"] == "duration: Input should be less than or equal to 10"


def test_liftsim_solve_names_every_bad_field(tmp_path, capsys):
    from types import SimpleNamespace

    from liftsim.cli.solve import solve_command

    path = tmp_path / "task.json"
    path.write_text(json.dumps({**SEED_TASK, "duration": 0.0, "box": {**SEED_TASK["box"], "mass": -1}}))
    assert solve_command(SimpleNamespace(task=str(path), output=None, quiet=False)) == 2  # EXIT_INVALID
    err = capsys.readouterr().err.strip()
    assert err == ("liftsim solve: invalid task: box.mass: Input should be greater than or equal to 0; "
                   "duration: Input should be greater than or equal to 0.3")
