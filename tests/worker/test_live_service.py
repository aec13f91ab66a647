"""Acceptance: the real `liftsim serve` + `liftsim worker` processes, real engine."""

from __future__ import annotations

import re

import httpx
import pytest
from sqlalchemy import func, select

from _constraint_check import check_result_constraints
from _live import live_service, read_sse, wait_until
from liftsim.db.engine import read_session
from liftsim.db.models import Job, Result

pytestmark = pytest.mark.slow


def audit(db_url: str) -> dict[str, tuple[str, int, int]]:
    """job id -> (status, attempts, number of results)."""
    with read_session(db_url) as s:
        n_results = dict(s.execute(select(Result.job_id, func.count()).group_by(Result.job_id)).all())
        return {j.id: (j.status, j.attempts, n_results.get(j.id, 0)) for j in s.scalars(select(Job))}


def test_a_quick_solve_still_streams_its_last_progress(db_url, seed_task):
    """The throttle on progress writes holds back every step of a solve quicker than it (here, all
    of them): the last one is written when the solve ends, so the stream gives a progress event
    before the terminal status and the finished job carries its last iteration."""
    with live_service(db_url, n_workers=1, env={"LIFTSIM_PROGRESS_MIN_INTERVAL_S": "600"}) as svc, svc.client() as c:
        job_id = c.post("/api/v1/jobs", json=seed_task).json()["id"]
        events = read_sse(c, f"/api/v1/jobs/{job_id}/events")
        kinds = [e for e, _ in events]
        assert kinds[-1] == "status" and events[-1][1]["status"] == "succeeded", events[-1]
        assert "progress" in kinds and kinds.index("progress") < len(kinds) - 1, kinds
        job = c.get(f"/api/v1/jobs/{job_id}").json()
        result = c.get(f"/api/v1/jobs/{job_id}/result").json()
        assert isinstance(job["progress"]["iteration"], int) and job["progress"]["iteration"] >= 0, job["progress"]
        assert job["progress"]["iteration"] <= result["solver"]["iterations"]  # one of the solve's own steps


def test_seed_task_end_to_end(db_url, seed_task):
    with live_service(db_url, n_workers=1) as svc, svc.client() as c:
        r = c.post("/api/v1/jobs", json=seed_task)
        assert r.status_code == 202
        job_id = r.json()["id"]
        events = read_sse(c, f"/api/v1/jobs/{job_id}/events")
        statuses = [d["status"] for e, d in events if e == "status"]
        order = ["queued", "running", "succeeded"]
        assert statuses[-1] == "succeeded" and statuses == sorted(set(statuses), key=order.index), statuses
        progress = [d for e, d in events if e == "progress"]
        assert progress and all(isinstance(p["iteration"], int) for p in progress)
        assert progress[-1]["inf_pr"] < 1e-6  # the converged iterate is feasible

        job = c.get(f"/api/v1/jobs/{job_id}").json()
        assert (job["status"], job["attempts"], job["has_result"], job["has_scene"]) == ("succeeded", 1, True, True)
        assert job["progress"]["iteration"] > 0 and job["finished_at"] >= job["started_at"] >= job["created_at"]

        res = c.get(f"/api/v1/jobs/{job_id}/result")
        assert res.status_code == 200 and res.headers["etag"].startswith('"')
        result = res.json()
        assert result["solver"]["success"] is True and result["task"] == job["task"]
        assert check_result_constraints(result) == []
        again = c.get(f"/api/v1/jobs/{job_id}/result", headers={"If-None-Match": res.headers["etag"]})
        assert again.status_code == 304 and again.headers["etag"] == res.headers["etag"] and not again.content

        scene = c.get(job["links"]["scene"])
        assert scene.status_code == 200 and scene.headers["content-type"] == "application/octet-stream"
        assert len(scene.content) > 1000
    assert audit(db_url) == {job_id: ("succeeded", 1, 1)}


def test_sigkill_mid_solve_loses_nothing(db_url, seed_task):
    slow = {"LIFTSIM_SOLVE_FUNCTION": "_faults:slow_solve", "LIFTSIM_TEST_DELAY_S": "120"}
    with live_service(db_url, n_workers=0, env={"LIFTSIM_LEASE_SECONDS": "2"}) as svc, svc.client() as c:
        svc.start_worker(extra_env=slow)
        ids = [c.post("/api/v1/jobs", json={**seed_task, "name": f"lift {i}"}).json()["id"] for i in range(3)]
        running = wait_until(lambda: [j for j in ids if c.get(f"/api/v1/jobs/{j}").json()["status"] == "running"],
                             message="a job running on the slow worker")
        wait_until(lambda: c.get(f"/api/v1/jobs/{running[0]}").json()["progress"], message="progress from the solve")
        svc.kill_worker(0)  # SIGKILL, mid-solve
        assert c.get(f"/api/v1/jobs/{running[0]}").json()["status"] == "running"  # until its lease runs out
        svc.start_worker()  # the real solver
        jobs = [svc.wait_for_job(j) for j in ids]
        assert [j["status"] for j in jobs] == ["succeeded"] * 3
    state = audit(db_url)
    assert state[running[0]] == ("succeeded", 2, 1)
    assert all(state[j] == ("succeeded", 1, 1) for j in ids if j != running[0])


def test_four_workers_forty_jobs_no_double_claim(sqlite_url, seed_task):
    with live_service(sqlite_url, n_workers=4) as svc, svc.client() as c:
        ids = [c.post("/api/v1/jobs", json={**seed_task, "name": f"lift {i}", "box": {**seed_task["box"], "mass": 5 + i / 4}}).json()["id"]
               for i in range(40)]
        jobs = [svc.wait_for_job(j, timeout_s=300) for j in ids]
        logs = svc.logs(tail_chars=None)
    assert [j["status"] for j in jobs] == ["succeeded"] * 40
    state = audit(sqlite_url)
    assert len(state) == 40 and all(v == ("succeeded", 1, 1) for v in state.values()), state
    claims = re.findall(r"worker (\S+): job (\S+) attempt", logs)
    assert sorted(job for _, job in claims) == sorted(ids)  # each job claimed exactly once, by one worker
    assert len({worker for worker, _ in claims}) >= 2  # the claims really were concurrent
