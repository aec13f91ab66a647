"""Bounded load test on loopback: N concurrent clients submit tasks and poll their status while
two real workers solve them.

    .venv/bin/python bench/bench_load.py                 # 50 clients, 20 s, SQLite
    .venv/bin/python bench/bench_load.py --database-url postgresql+psycopg://root@127.0.0.1:5432/test

Starts `liftsim serve` and two `liftsim worker` processes (tests/_live.py) on a temporary
database (or the one given; PostgreSQL gets its own throw-away database), then runs the clients
for a fixed time. Each client is one user with its own API key (so the per-user queue cap is
per client, as in a deployment), starts within the first second, submits the seed task, polls GET /jobs/{id} every
--poll-interval seconds until the job ends (or --max-poll-s passes), then submits the next.
Prints p50/p99/max latency per route and the error count (any non-2xx or transport error).
Goal: p99 < 100 ms for GET /jobs/{id}, zero errors. Only 127.0.0.0/8 is ever contacted.
"""

from __future__ import annotations

import argparse
import asyncio
import ipaddress
import os
import random
import secrets
import statistics
import sys
import time
from collections import defaultdict
from contextlib import contextmanager, nullcontext
from pathlib import Path
from urllib.parse import urlsplit

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from _live import TEST_ENV, live_service  # noqa: E402

from liftsim.problem.task import SEED_TASK  # noqa: E402
from liftsim.settings import Settings  # noqa: E402
import figures  # noqa: E402  (bench/, the script's own directory)

TERMINAL = {"succeeded", "failed", "cancelled"}


def _require_loopback(url: str) -> None:
    host = urlsplit(url).hostname or ""
    if ipaddress.ip_address(host) not in ipaddress.ip_network("127.0.0.0/8"):
        raise SystemExit(f"refusing to load-test {host}: only 127.0.0.0/8 is allowed")


class Stats:
    def __init__(self) -> None:
        self.latency_s: dict[str, list[float]] = defaultdict(list)
        self.errors: dict[str, int] = defaultdict(int)
        self.error_samples: list[str] = []
        self.submitted = self.finished = 0

    def record(self, route: str, t0: float, response: httpx.Response | None, error: str | None = None) -> None:
        self.latency_s[route].append(time.perf_counter() - t0)
        if error is not None or response is None or response.status_code >= 300:
            self.errors[route] += 1
            if len(self.error_samples) < 5:
                self.error_samples.append(f"{route}: {error or f'{response.status_code} {response.text[:200]}'}")


async def _client(base: str, key: str, stats: Stats, stop_at: float, poll_s: float, max_poll_s: float, n: int) -> None:
    async with httpx.AsyncClient(base_url=base, headers={"X-API-Key": key}, timeout=30) as http:
        await asyncio.sleep(random.uniform(0, 1.0))  # clients are not synchronised in real life
        i = 0
        while time.monotonic() < stop_at:
            i += 1
            t0 = time.perf_counter()
            try:
                r = await http.post("/api/v1/jobs", json={**SEED_TASK, "name": f"bench {n}.{i}"})
            except httpx.HTTPError as exc:
                stats.record("POST /jobs", t0, None, repr(exc))
                continue
            stats.record("POST /jobs", t0, r)
            if r.status_code != 202:
                await asyncio.sleep(poll_s)
                continue
            stats.submitted += 1
            job_id = r.json()["id"]
            poll_until = time.monotonic() + max_poll_s
            while time.monotonic() < min(stop_at, poll_until):
                await asyncio.sleep(poll_s)
                t0 = time.perf_counter()
                try:
                    r = await http.get(f"/api/v1/jobs/{job_id}")
                except httpx.HTTPError as exc:
                    stats.record("GET /jobs/{id}", t0, None, repr(exc))
                    continue
                stats.record("GET /jobs/{id}", t0, r)
                if r.status_code == 200 and r.json()["status"] in TERMINAL:
                    stats.finished += 1
                    break


def _pct(values: list[float], q: float) -> float:
    if len(values) == 1:
        return values[0]
    return statistics.quantiles(values, n=100, method="inclusive")[q - 1]


async def _run(base: str, keys: list[str], duration_s: float, poll_s: float, max_poll_s: float) -> Stats:
    stats = Stats()
    stop_at = time.monotonic() + duration_s
    await asyncio.gather(*(_client(base, k, stats, stop_at, poll_s, max_poll_s, n) for n, k in enumerate(keys)))
    return stats


@contextmanager
def _pg_database(base_url: str):
    import psycopg
    from sqlalchemy.engine import make_url

    admin = base_url.replace("postgresql+psycopg://", "postgresql://", 1)
    name = f"liftsim_bench_{secrets.token_hex(4)}"
    with psycopg.connect(admin, autocommit=True) as conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    try:
        yield make_url(base_url).set(database=name).render_as_string(hide_password=False)
    finally:
        with psycopg.connect(admin, autocommit=True) as conn:
            conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--clients", type=int, default=50)
    ap.add_argument("--duration-s", type=float, default=20.0)
    ap.add_argument("--poll-interval", type=float, default=0.25, help="s between a client's status polls")
    ap.add_argument("--max-poll-s", type=float, default=5.0, help="stop polling a job after this and submit the next")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--api-nice", type=int, default=None,
                    help="renice the API process and this client to N (e.g. -10, needs root) so the figures "
                         "show the API's own latency on a machine whose cores are busy with other work")
    ap.add_argument("--worker-nice", type=int, default=None,
                    help="renice the workers and their solver children to N (e.g. 10): solving yields the "
                         "CPU to the API, as on a host that runs both")
    ap.add_argument("--database-url", default=os.environ.get("LIFTSIM_BENCH_DATABASE_URL"),
                    help="postgresql+psycopg://... (a throw-away database is created in it); default: temp SQLite")
    args = ap.parse_args()

    keys = [f"bench-{n:02d}-{secrets.token_hex(8)}" for n in range(args.clients)]
    api_keys = ",".join(f"user{n:02d}:{k}" for n, k in enumerate(keys))
    pg = _pg_database(args.database_url) if args.database_url else None
    with (pg if pg is not None else nullcontext()) as db_url:
        # production defaults for the queue timings (tests/_live.py shortens them for tests,
        # which multiplies heartbeat/claim writes)
        fields = Settings.model_fields
        env = {name: str(fields[name[len("LIFTSIM_"):].lower()].default) for name in TEST_ENV}
        env["LIFTSIM_LOG_LEVEL"] = "WARNING"
        with live_service(db_url, n_workers=args.workers, env=env, api_keys=api_keys) as svc:
            _require_loopback(svc.base_url)
            print(f"API pid {svc.api.pid}, worker pids {[w.pid for w in svc.workers]} (for profilers)",
                  file=sys.stderr, flush=True)
            # warm-up outside the measurement: the first task check imports the engine in the API
            with svc.client(keys[0]) as c:
                warm = c.post("/api/v1/jobs", json={**SEED_TASK, "name": "warm-up"}).raise_for_status().json()["id"]
                c.get(f"/api/v1/jobs/{warm}").raise_for_status()
            if args.api_nice is not None:
                for pid in (svc.api.pid, os.getpid()):
                    _renice_all_threads(pid, args.api_nice)
            if args.worker_nice is not None:
                for pid in _descendants([w.pid for w in svc.workers]):
                    _renice_all_threads(pid, args.worker_nice)
            load_before = os.getloadavg()[0]
            cpu0, client_cpu0 = _cpu_s(svc.api.pid), time.process_time()
            t0 = time.monotonic()
            stats = asyncio.run(_run(svc.base_url, keys, args.duration_s, args.poll_interval, args.max_poll_s))
            elapsed = time.monotonic() - t0
            api_cpu_s, client_cpu_s = _cpu_s(svc.api.pid) - cpu0, time.process_time() - client_cpu0
            load_after = os.getloadavg()[0]
    backend = "PostgreSQL" if args.database_url else "SQLite"
    nice = "" if args.api_nice is None else f", API and client reniced to {args.api_nice}"
    nice += "" if args.worker_nice is None else f", workers reniced to {args.worker_nice}"
    print(f"load: {args.clients} clients, {elapsed:.1f} s, {args.workers} workers, {backend}, "
          f"poll every {args.poll_interval:g} s{nice}")
    print(f"{'route':<16} {'n':>6} {'req/s':>7} {'p50 ms':>8} {'p99 ms':>8} {'max ms':>8} {'errors':>7}")
    for route in ("POST /jobs", "GET /jobs/{id}"):
        lat = stats.latency_s.get(route, [])
        if not lat:
            print(f"{route:<16} {0:>6}")
            continue
        print(f"{route:<16} {len(lat):>6} {len(lat) / elapsed:>7.1f} {1e3 * _pct(lat, 50):>8.1f} "
              f"{1e3 * _pct(lat, 99):>8.1f} {1e3 * max(lat):>8.1f} {stats.errors.get(route, 0):>7}")
    total_errors = sum(stats.errors.values())
    n_requests = sum(len(v) for v in stats.latency_s.values())
    print(f"API process CPU: {api_cpu_s:.1f} s over {elapsed:.1f} s ({100 * api_cpu_s / elapsed:.0f}% of one core), "
          f"{1e3 * api_cpu_s / max(1, n_requests):.1f} ms CPU per request; "
          f"1-min load average {load_before:.1f} -> {load_after:.1f} on {os.cpu_count()} cores")
    print(f"load-generator CPU: {client_cpu_s:.1f} s ({100 * client_cpu_s / elapsed:.0f}% of one core; "
          "near 100% means the client, not the API, bounds the latencies)")
    print(f"jobs submitted {stats.submitted}, seen finished by their client {stats.finished}; errors {total_errors}")
    for sample in stats.error_samples:
        print("  error:", sample)
    get = stats.latency_s.get("GET /jobs/{id}", [])
    ok = bool(get) and _pct(get, 99) < 0.100 and total_errors == 0
    print("goal (GET /jobs/{id} p99 < 100 ms, zero errors):", "met" if ok else "NOT met")
    return 0


def _renice_all_threads(pid: int, nice: int) -> None:
    """Linux priorities are per thread: renice every thread of `pid` (new ones inherit it)."""
    for tid in os.listdir(f"/proc/{pid}/task"):
        os.setpriority(os.PRIO_PROCESS, int(tid), nice)


def _descendants(pids: list[int]) -> list[int]:
    """`pids` and all their descendants (from /proc/*/stat parent links)."""
    parent = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                parent[int(entry)] = int(Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()[1])
            except OSError:
                pass
    out, frontier = list(pids), list(pids)
    while frontier:
        frontier = [p for p, pp in parent.items() if pp in frontier]
        out += frontier
    return out


def _cpu_s(pid: int) -> float:
    """utime + stime of a process, from /proc (Linux)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


if __name__ == "__main__":
    sys.exit(figures.run(main, "load", "Closed-loop load on loopback",
                         "Clients submitting and polling while two workers solve (docs/benchmarks.md)."))
