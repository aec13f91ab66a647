"""DELETE of a user's own jobs and sweeps (docs/api.md, "Deleting"): 204, and the job's result
and scene go with it; another user's (or a missing) job or sweep is a 404 and stays.

Before, both answered 405: nothing could be removed."""

from __future__ import annotations

import pytest
from sqlalchemy import func, select, update

from liftsim.db import queue, redesigns
from liftsim.db.engine import read_session, write_session
from liftsim.db.models import Job, Result, Sweep
from liftsim.problem.task import SEED_TASK

ALICE, BOB = {"X-API-Key": "alice-key-0001"}, {"X-API-Key": "bob-key-0002"}
SWEEP = {"base_task": dict(SEED_TASK), "grid": {"box.mass": [5.0, 6.0, 7.0]}}


@pytest.fixture
def api(client_factory):
    return client_factory(api_keys="alice:alice-key-0001,bob:bob-key-0002")


def _url(api) -> str:
    return api.app.state.settings.database_url


def _submit(api, headers=ALICE, **task) -> str:
    r = api.post("/api/v1/jobs", json={**SEED_TASK, **task}, headers=headers)
    assert r.status_code == 202, r.text
    return r.json()["id"]


def _finish(api, job_id: str, scene: bytes | None = b"viser") -> None:
    """Claim `job_id` and store a result for it, as a worker would (no other job is queued)."""
    with write_session(_url(api)) as s:
        c = queue.claim(s, "test-worker", 30)
    assert c.job_id == job_id
    with write_session(_url(api)) as s:
        assert queue.complete(s, job_id, c.token, '{"stored": true}', scene)


def _rows(api, model, *where) -> int:
    with read_session(_url(api)) as s:
        return s.scalar(select(func.count()).select_from(model).where(*where))


def test_delete_a_finished_job_removes_it_its_result_and_scene(api):
    job_id = _submit(api)
    _finish(api, job_id)
    kept = _submit(api, name="kept")
    assert api.get(f"/api/v1/jobs/{job_id}/result", headers=ALICE).status_code == 200
    r = api.delete(f"/api/v1/jobs/{job_id}", headers=ALICE)
    assert r.status_code == 204 and r.content == b""
    assert _rows(api, Job, Job.id == job_id) == 0 and _rows(api, Result, Result.job_id == job_id) == 0
    for path in ("", "/result", "/scene.viser", "/result.csv"):
        assert api.get(f"/api/v1/jobs/{job_id}{path}", headers=ALICE).status_code == 404, path
    assert [j["id"] for j in api.get("/api/v1/jobs", headers=ALICE).json()["data"]] == [kept]
    assert api.delete(f"/api/v1/jobs/{job_id}", headers=ALICE).status_code == 404  # gone already


def test_another_users_or_a_missing_job_is_404_and_stays(api):
    job_id = _submit(api)
    r = api.delete(f"/api/v1/jobs/{job_id}", headers=BOB)
    assert r.status_code == 404 and r.headers["content-type"].startswith("application/problem+json")
    assert api.delete("/api/v1/jobs/no-such-job", headers=ALICE).status_code == 404
    assert api.get(f"/api/v1/jobs/{job_id}", headers=ALICE).json()["status"] == "queued"


def test_delete_a_running_job_stops_its_worker_and_stores_nothing(api):
    job_id = _submit(api)
    with write_session(_url(api)) as s:
        c = queue.claim(s, "test-worker", 30)
    assert c.job_id == job_id
    assert api.delete(f"/api/v1/jobs/{job_id}", headers=ALICE).status_code == 204
    with write_session(_url(api)) as s:  # the worker's next heartbeat says stop; its result is refused
        assert not queue.heartbeat(s, job_id, c.token, 30, {"iteration": 9})
        assert not queue.complete(s, job_id, c.token, '{"late": true}', b"scene")
        assert queue.fail(s, job_id, c.token, "late") is None
    assert _rows(api, Job, Job.id == job_id) == 0 and _rows(api, Result, Result.job_id == job_id) == 0


def test_delete_a_sweep_removes_it_and_all_its_jobs(api):
    r = api.post("/api/v1/sweeps", json=SWEEP, headers=ALICE)
    assert r.status_code == 202, r.text
    sweep_id, job_ids = r.json()["id"], r.json()["job_ids"]
    _finish(api, job_ids[0])
    other = api.post("/api/v1/sweeps", json=SWEEP, headers=ALICE).json()["id"]
    lone = _submit(api, name="not in a sweep")
    assert api.delete(f"/api/v1/sweeps/{sweep_id}", headers=BOB).status_code == 404
    assert _rows(api, Job, Job.sweep_id == sweep_id) == 3
    assert api.delete(f"/api/v1/sweeps/{sweep_id}", headers=ALICE).status_code == 204
    assert _rows(api, Sweep, Sweep.id == sweep_id) == 0
    assert _rows(api, Job, Job.id.in_(job_ids)) == 0 and _rows(api, Result, Result.job_id.in_(job_ids)) == 0
    assert api.get(f"/api/v1/sweeps/{sweep_id}", headers=ALICE).status_code == 404
    assert api.delete(f"/api/v1/sweeps/{sweep_id}", headers=ALICE).status_code == 404
    # the owner's other sweep and job are untouched
    assert api.get(f"/api/v1/sweeps/{other}", headers=ALICE).json()["n_points"] == 3
    assert api.get(f"/api/v1/jobs/{lone}", headers=ALICE).status_code == 200


def test_a_job_deleted_from_a_sweep_shows_as_missing(api):
    body = api.post("/api/v1/sweeps", json=SWEEP, headers=ALICE).json()
    assert api.delete(f"/api/v1/jobs/{body['job_ids'][1]}", headers=ALICE).status_code == 204
    sweep = api.get(f"/api/v1/sweeps/{body['id']}", headers=ALICE).json()
    assert [row["status"] for row in sweep["rows"]] == ["queued", "missing", "queued"]


def test_allow_names_delete_on_a_job_and_a_sweep(api):
    job_id = _submit(api)
    sweep_id = api.post("/api/v1/sweeps", json=SWEEP, headers=ALICE).json()["id"]
    for path, methods in ((f"/api/v1/jobs/{job_id}", {"GET", "DELETE"}), (f"/api/v1/sweeps/{sweep_id}", {"GET", "DELETE"})):
        r = api.put(path, headers=ALICE)
        assert r.status_code == 405
        assert {m.strip() for m in r.headers["allow"].split(",")} == methods, path


def test_a_deleted_suggestion_leaves_its_redesign_without_a_link(api):
    """Deleting one suggestion's job (a solve whose parent is the job redesigned) keeps the
    suggestion in the parent's result and in its redesign, with `job` null, ETag new; the other
    suggestion keeps its link."""
    import json

    parent = _submit(api)
    _finish(api, parent)
    with write_session(_url(api)) as s:
        kids = [queue.enqueue(s, {**SEED_TASK, "name": f"suggestion {k}"}, "alice", parent_id=parent)[0].id for k in range(2)]
        driver = redesigns.create(s, s.get(Job, parent), ["box.mass", "end.x"], 2, 3).id
        items = [{"field": f, "value": v, "level": "warn", "target": "warn", "job": k}
                 for f, v, k in (("box.mass", 6.0, kids[0]), ("end.x", 0.5, kids[1]))]
        res = s.get(Result, parent)
        res.result_json = json.dumps({"stored": True, "analysis": {"redesign": items}})
        s.add(Result(job_id=driver, result_json=json.dumps({"suggestions": [{**it, "solves": 1, "exact": True} for it in items],
                                                            "text": "caution"}), etag='"d"', scene=None,
                     created_at=res.created_at))
        s.execute(update(Job).where(Job.id == driver).values(status="succeeded"))
    before = api.get(f"/api/v1/jobs/{parent}/result", headers=ALICE).headers["etag"]
    assert api.delete(f"/api/v1/jobs/{kids[0]}", headers=ALICE).status_code == 204
    after = api.get(f"/api/v1/jobs/{parent}/result", headers=ALICE)
    assert [it["job"] for it in after.json()["analysis"]["redesign"]] == [None, kids[1]]
    assert after.headers["etag"] != before
    redesign = api.get(f"/api/v1/jobs/{parent}/redesign", headers=ALICE)
    assert redesign.status_code == 200, redesign.text
    assert [it["job"] for it in redesign.json()["suggestions"]] == [None, kids[1]]
    assert api.get(f"/api/v1/jobs/{kids[1]}", headers=ALICE).status_code == 200
