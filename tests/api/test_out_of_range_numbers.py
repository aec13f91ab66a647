"""Every number POST /jobs and POST /sweeps accept is finite and within its physical range:
anything else is a 422 naming the field, before anything is stored (never a 500).

Before: an explicit subject's segments took any positive number (a 1e308 m shank was queued),
and a sweep grid value beyond every float (10**400, valid JSON) answered 500."""

from __future__ import annotations

import copy

import pytest
from sqlalchemy import func, select

from liftsim.db.engine import read_session
from liftsim.db.models import Job, Sweep
from liftsim.problem.task import SEED_TASK

SEGMENTS = {s: {"length": 0.4, "mass": 5.0, "com": 0.2, "inertia": 0.05}
            for s in ("shank", "thigh", "trunk", "upper_arm", "forearm", "head")}
HUGE_INT = "1" + "0" * 400  # a JSON integer no float can hold
BIG = ["1e308", "-1e308", str(10**30), HUGE_INT, "-" + HUGE_INT]


def _stored(client) -> tuple[int, int]:
    with read_session(client.app.state.settings.database_url) as s:
        return s.scalar(select(func.count()).select_from(Job)), s.scalar(select(func.count()).select_from(Sweep))


def _post(client, path: str, body: dict, field: str, literal: str):
    """POST `body` with the number 12345.5 at `field` replaced by `literal` (as written in JSON)."""
    import json

    text = json.dumps(body).replace("12345.5", literal)
    return client.post(path, content=text, headers={"content-type": "application/json"})


def _with(task: dict, path: str, value) -> dict:
    task = copy.deepcopy(task)
    node = task
    *parents, last = path.split(".")
    for p in parents:
        node = node[p]
    node[last] = value
    return task


@pytest.mark.parametrize("literal", BIG)
@pytest.mark.parametrize("path", ["subject.segments.shank.length", "subject.segments.trunk.mass",
                                  "subject.segments.forearm.com", "subject.segments.head.inertia"])
def test_job_with_an_out_of_range_segment_is_422_and_not_stored(client, path, literal):
    task = _with({**SEED_TASK, "subject": {"segments": SEGMENTS}}, path, 12345.5)
    r = _post(client, "/api/v1/jobs", task, path, literal)
    assert r.status_code == 422, r.text
    assert [e["field"] for e in r.json()["errors"]] == [path]
    assert _stored(client) == (0, 0)


@pytest.mark.parametrize("literal", BIG)
@pytest.mark.parametrize("path", ["box.mass", "start.x", "duration", "ergonomics.frequency_per_min",
                                  "objective.weights.dynamic_effort", "transcription.n_nodes"])
def test_job_with_an_out_of_range_number_anywhere_is_422(client, path, literal):
    base = {**SEED_TASK, "ergonomics": {"frequency_per_min": 1.0},
            "objective": {"weights": {"ankle_torque": 1.0, "dynamic_effort": 0.1}},
            "transcription": {"kind": "collocation", "n_nodes": 20}}
    r = _post(client, "/api/v1/jobs", _with(base, path, 12345.5), path, literal)
    assert r.status_code == 422, r.text
    assert [e["field"] for e in r.json()["errors"]] == [path]
    assert _stored(client) == (0, 0)


@pytest.mark.parametrize("literal", BIG)
@pytest.mark.parametrize("path", ["box.mass", "duration", "start.y", "transcription.n_nodes"])
def test_sweep_with_an_out_of_range_grid_value_is_422_and_not_stored(client, path, literal):
    base = {**SEED_TASK, "transcription": {"kind": "collocation", "n_nodes": 20}}
    spec = {"base_task": base, "grid": {path: [12345.5]}}
    r = _post(client, "/api/v1/sweeps", spec, path, literal)
    assert r.status_code == 422, r.text
    assert [e["field"] for e in r.json()["errors"]] == [f"grid.{path}"]
    assert len(r.json()["errors"][0]["message"]) < 300  # a 400-digit value is not echoed whole
    assert _stored(client) == (0, 0)


@pytest.mark.parametrize("literal", BIG)
def test_sweep_with_an_out_of_range_base_task_segment_is_422(client, literal):
    base = _with({**SEED_TASK, "subject": {"segments": SEGMENTS}}, "subject.segments.thigh.length", 12345.5)
    r = _post(client, "/api/v1/sweeps", {"base_task": base, "grid": {"box.mass": [5.0, 6.0]}}, "", literal)
    assert r.status_code == 422, r.text
    assert [e["field"] for e in r.json()["errors"]] == ["base_task.subject.segments.thigh.length"]
    assert _stored(client) == (0, 0)
