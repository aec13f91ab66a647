"""Fair sharing on a live service: user A queues 40 jobs, then user B queues 1; how many of A's
jobs had started when B's started? (One API, one worker, real solves; docs/api.md, "How jobs run".)

    .venv/bin/python bench/bench_fair_queue.py [--database-url URL] [--n-a 40] [--repeat N]

Prints, per run, the number of A's jobs whose `started_at` precedes B's, and the median over
runs. Everything still queued is deleted afterwards (DELETE /jobs/{id}). No assertions: the
tests (tests/db/test_fair_share.py) hold the rule.
"""

from __future__ import annotations

import argparse
import datetime as dt
import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

from liftsim.problem.task import SEED_TASK  # noqa: E402
import figures  # noqa: E402  (bench/, the script's own directory)

KEY_A, KEY_B = "bench-alice-key-0001", "bench-bob-key-0002"


def _time(value: str | None) -> dt.datetime | None:
    return dt.datetime.fromisoformat(value.removesuffix("Z")) if value else None


def one_run(svc, n_a: int) -> dict:
    with svc.client(KEY_A) as a, svc.client(KEY_B) as b:
        t0 = time.monotonic()
        a_ids = [a.post("/api/v1/jobs", json={**SEED_TASK, "name": f"A{i}"}).raise_for_status().json()["id"]
                 for i in range(n_a)]
        submit_s = time.monotonic() - t0
        b_id = b.post("/api/v1/jobs", json={**SEED_TASK, "name": "B"}).raise_for_status().json()["id"]
        b_job = svc.wait_for_job(b_id, statuses={"running", "succeeded", "failed"}, timeout_s=60 * n_a, api_key=KEY_B)
        wait_s = time.monotonic() - t0 - submit_s
        b_queued, b_started = _time(b_job["created_at"]), _time(b_job["started_at"])
        a_started = [_time(a.get(f"/api/v1/jobs/{j}").raise_for_status().json()["started_at"]) for j in a_ids]
        started_before = sum(1 for t in a_started if t is not None and t < b_started)
        started_at_submit = sum(1 for t in a_started if t is not None and t < b_queued)
        for j in a_ids:  # leave nothing queued for the next run
            a.delete(f"/api/v1/jobs/{j}")
        b.delete(f"/api/v1/jobs/{b_id}")
    return {"a_started_before_b": started_before, "a_started_before_b_was_queued": started_at_submit,
            "a_submit_s": round(submit_s, 2), "b_wait_s": round(wait_s, 2)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--database-url", default=None, help="default: a temporary SQLite file")
    ap.add_argument("--n-a", type=int, default=40, help="jobs user A queues first")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    from _live import live_service

    keys = f"alice:{KEY_A},bob:{KEY_B}"
    env = {"LIFTSIM_MAX_QUEUED_PER_USER": str(max(200, args.n_a + 1))}
    with live_service(args.database_url, n_workers=1, api_keys=keys, env=env) as svc:
        with svc.client(KEY_A) as a:  # the worker's solver is warm before the runs start
            warm = a.post("/api/v1/jobs", json={**SEED_TASK, "name": "warm-up"}).raise_for_status().json()["id"]
        svc.wait_for_job(warm, timeout_s=600, api_key=KEY_A)
        runs = [one_run(svc, args.n_a) for _ in range(args.repeat)]
    for i, r in enumerate(runs):
        print(f"run {i + 1}: {r['a_started_before_b']} of A's {args.n_a} jobs had started when B's started "
              f"({r['a_started_before_b_was_queued']} of them before B's was queued; A queued its jobs in "
              f"{r['a_submit_s']} s, B's waited {r['b_wait_s']} s)")
    print(f"median over {len(runs)} run(s): {statistics.median(r['a_started_before_b'] for r in runs)} of A's jobs "
          f"started before B's")
    return 0


if __name__ == "__main__":
    raise SystemExit(figures.run(main, "fair_queue", "Fair share between users",
                         "User A queues jobs, then user B one: how many of A's had started before B's (docs/benchmarks.md)."))
