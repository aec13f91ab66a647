"""Scale-out on PostgreSQL: two API processes and three workers on one database, 60 jobs.

Every job must end `succeeded` exactly once with one result; no job is claimed twice for the
same attempt (audited from the workers' own claim logs against the jobs' attempt counters);
and a worker SIGKILLed mid-solve loses nothing: its job's lease runs out and another worker
finishes it (attempt 2). Jobs are seed tasks (paper transcription, a fraction of a second
each); the first three carry a short delay in front of the real solve (tests/_faults.py) so a
worker is surely mid-solve when it is killed.
"""

from __future__ import annotations

import signal
from collections import Counter

import pytest
from _live import free_port, live_service, wait_until
from _procs import FAULTS_ENV, alive, claims_in_logs, jobs, lease_pid, result_counts, successes_in_logs

from liftsim.problem.task import SEED_TASK

pytestmark = [pytest.mark.slow, pytest.mark.postgres]
N_JOBS = 60


def test_two_apis_three_workers_sixty_jobs_one_sigkill(pg_database_url: str) -> None:
    with live_service(pg_database_url, n_workers=3, env=FAULTS_ENV) as svc:
        second_port = free_port()
        svc.start_api(port=second_port)
        bases = [svc.base_url, f"http://127.0.0.1:{second_port}"]
        import httpx

        ids = []
        with httpx.Client(timeout=30) as http:
            for i in range(N_JOBS):
                name = "slow:3" if i < 3 else f"seed {i}"
                r = http.post(f"{bases[i % 2]}/api/v1/jobs", json={**SEED_TASK, "name": name})
                assert r.status_code == 202, r.text
                ids.append(r.json()["id"])
        assert len(set(ids)) == N_JOBS

        # SIGKILL a worker while it holds a delayed (so certainly unfinished) job, once it has logged
        # its claim (it commits the claim, then logs it: killed in between, the audit below would
        # miss the first attempt's claim)
        def running_slow():
            logged = {(job, attempt) for _, job, attempt in claims_in_logs(svc.log_dir)}
            return [j for j in jobs(pg_database_url)
                    if j["status"] == "running" and j["task"]["name"] == "slow:3" and lease_pid(j["lease_owner"])
                    and (j["id"], j["attempts"]) in logged]
        victim_job = wait_until(running_slow, timeout_s=60, message="a worker running a delayed job")[0]
        victim_pid = lease_pid(victim_job["lease_owner"])
        index = [w.pid for w in svc.workers].index(victim_pid)
        svc.kill_worker(index, signal.SIGKILL)
        assert not alive(victim_pid)

        def all_done():
            rows = jobs(pg_database_url)
            return rows if all(r["status"] in ("succeeded", "failed", "cancelled") for r in rows) else None
        rows = wait_until(all_done, timeout_s=600, interval_s=0.5, message="all 60 jobs finished")

        by_id = {r["id"]: r for r in rows}
        assert set(by_id) == set(ids)
        assert Counter(r["status"] for r in rows) == {"succeeded": N_JOBS}, svc.logs()
        # exactly one result per job
        assert result_counts(pg_database_url) == {i: 1 for i in ids}
        # the killed worker's job was finished by another worker on its second attempt
        assert by_id[victim_job["id"]]["attempts"] == 2

        # claim audit: each (job, attempt) was claimed by exactly one worker, every job's claims
        # are attempts 1..n with n its attempt counter, and only the killed job needed two
        claims = claims_in_logs(svc.log_dir)
        pairs = Counter((job, attempt) for _, job, attempt in claims)
        assert all(n == 1 for n in pairs.values()), [p for p, n in pairs.items() if n > 1]
        per_job: dict[str, list[int]] = {}
        for _, job, attempt in claims:
            per_job.setdefault(job, []).append(attempt)
        for job_id, row in by_id.items():
            assert sorted(per_job[job_id]) == list(range(1, row["attempts"] + 1)), (job_id, per_job[job_id])
        assert [j for j, r in by_id.items() if r["attempts"] != 1] == [victim_job["id"]]
        # and each job was reported succeeded by exactly one worker
        done = Counter(job for _, job in successes_in_logs(svc.log_dir))
        assert done == {i: 1 for i in ids}
        # the work was spread: every surviving worker solved something
        survivors = {w for w, _, _ in claims} - {w for w, j, a in claims if j == victim_job["id"] and a == 1}
        assert len(survivors) == 2
