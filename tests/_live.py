"""Real LiftSim processes for tests: `liftsim serve` and `liftsim worker` on a free port.

    from _live import live_service
    with live_service(db_url, n_workers=2) as svc:      # db_url from the `db_url`/`sqlite_url` fixtures
        r = svc.client().post("/api/v1/jobs", json=task)
        job = svc.wait_for_job(r.json()["id"])          # until a terminal status
        svc.kill_worker(0)                              # SIGKILL (or sig=signal.SIGTERM)
        svc.start_worker()

Defaults suit tests: short lease/heartbeat/poll (override through `env`). Processes log to files
in a temporary folder; `svc.logs()` returns them (printed automatically when the block raises).
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Iterator

import httpx

REPO = Path(__file__).resolve().parents[1]
TESTS = Path(__file__).resolve().parent
TERMINAL = {"succeeded", "failed", "cancelled"}


def read_sse(client: httpx.Client, path: str, timeout: float = 120) -> list[tuple[str, dict]]:
    """Every (event, data) of a Server-Sent Events stream, read until the server ends it."""
    events, event = [], None
    with client.stream("GET", path, timeout=timeout) as resp:
        assert resp.status_code == 200 and resp.headers["content-type"].startswith("text/event-stream"), resp.read()
        for line in resp.iter_lines():
            if line.startswith("event: "):
                event = line[7:]
            elif line.startswith("data: "):
                events.append((event, json.loads(line[6:])))
    return events

TEST_ENV = {
    "LIFTSIM_LEASE_SECONDS": "3",
    "LIFTSIM_HEARTBEAT_SECONDS": "0.3",
    "LIFTSIM_POLL_SECONDS": "0.1",
    "LIFTSIM_PROGRESS_MIN_INTERVAL_S": "0.1",
    "LIFTSIM_SHUTDOWN_GRACE_S": "10",
}


# Debian's Chromium as the browser tests drive it (Playwright cannot download its own here)
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def liftsim_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "liftsim.cli", *args]


class LiveService:
    def __init__(self, db_url: str, env: dict[str, str], log_dir: Path, port: int):
        self.db_url, self.env, self.log_dir, self.port = db_url, env, log_dir, port
        self.base_url = f"http://127.0.0.1:{port}"
        self.api: subprocess.Popen | None = None
        self.workers: list[subprocess.Popen] = []
        self._spawned: list[subprocess.Popen] = []  # every process, so stop() leaves none behind
        self._n = 0

    # ---------------------------------------------------------------- processes
    def _spawn(self, name: str, *args: str, extra_env: dict[str, str] | None = None) -> subprocess.Popen:
        self._n += 1
        log = open(self.log_dir / f"{self._n:02d}-{name}.log", "wb")
        env = dict(self.env, **(extra_env or {}))
        proc = subprocess.Popen(liftsim_cmd(*args), env=env, stdout=log, stderr=subprocess.STDOUT, cwd=REPO,
                                start_new_session=True)
        self._spawned.append(proc)
        return proc

    def start_api(self, extra_env: dict[str, str] | None = None, port: int | None = None) -> subprocess.Popen:
        """Start (another) API process; the first one is `self.api` on `self.port`."""
        port = port or self.port
        proc = self._spawn("api", "serve", "--host", "127.0.0.1", "--port", str(port), extra_env=extra_env)
        wait_http(f"http://127.0.0.1:{port}/api/v1/health", proc)
        if self.api is None:
            self.api = proc
        return proc

    def start_worker(self, extra_env: dict[str, str] | None = None) -> subprocess.Popen:
        proc = self._spawn("worker", "worker", extra_env=extra_env)
        self.workers.append(proc)
        return proc

    def kill_worker(self, index: int, sig: int = signal.SIGKILL) -> None:
        proc = self.workers[index]
        proc.send_signal(sig)
        if sig == signal.SIGKILL:
            proc.wait(timeout=10)

    def stop(self) -> None:
        procs = [p for p in self._spawned if p.poll() is None]
        for p in procs:
            p.send_signal(signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    def logs(self, tail_chars: int | None = 6000) -> str:
        """Every process's output (the last `tail_chars` of each; None = all)."""
        return "\n".join(f"===== {f.name}\n{f.read_text(errors='replace')[-(tail_chars or 0):]}"
                         for f in sorted(self.log_dir.glob("*.log")))

    # ---------------------------------------------------------------- HTTP helpers
    def client(self, api_key: str | None = None, **kw) -> httpx.Client:
        headers = {"X-API-Key": api_key} if api_key else {}
        return httpx.Client(base_url=self.base_url, headers=headers, timeout=30, **kw)

    def wait_for_job(self, job_id: str, statuses=TERMINAL, timeout_s: float = 120, api_key: str | None = None) -> dict:
        with self.client(api_key) as c:
            deadline = time.monotonic() + timeout_s
            while True:
                job = c.get(f"/api/v1/jobs/{job_id}").raise_for_status().json()
                if job["status"] in statuses:
                    return job
                if time.monotonic() > deadline:
                    raise TimeoutError(f"job {job_id} still {job['status']} after {timeout_s} s\n{self.logs()}")
                time.sleep(0.1)

    def solved(self, task: dict, timeout_s: float = 300) -> tuple[str, dict]:
        """(job id, result) of `task`, submitted and waited for; fails unless the job succeeded."""
        with self.client() as c:
            job_id = c.post("/api/v1/jobs", json=task).raise_for_status().json()["id"]
            job = self.wait_for_job(job_id, timeout_s=timeout_s)
            assert job["status"] == "succeeded", job
            return job_id, c.get(f"/api/v1/jobs/{job_id}/result").raise_for_status().json()


def wait_http(url: str, proc: subprocess.Popen | None = None, timeout_s: float = 60) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if proc is not None and proc.poll() is not None:
            raise RuntimeError(f"process exited with {proc.returncode} before {url} answered")
        try:
            if httpx.get(url, timeout=2).status_code == 200:
                return
        except httpx.HTTPError:
            pass
        time.sleep(0.1)
    raise TimeoutError(f"{url} did not answer within {timeout_s} s")


def wait_until(predicate, timeout_s: float = 60, interval_s: float = 0.1, message: str = "condition"):
    deadline = time.monotonic() + timeout_s
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise TimeoutError(f"{message} not met within {timeout_s} s")
        time.sleep(interval_s)


@contextlib.contextmanager
def live_service(db_url: str | None = None, n_workers: int = 1, env: dict[str, str] | None = None,
                 api_keys: str = "", serve: bool = True) -> Iterator[LiveService]:
    """Migrate `db_url` (default: a temporary SQLite file), start the API and `n_workers` workers."""
    with tempfile.TemporaryDirectory(prefix="liftsim-live-") as tmp:
        tmp_path = Path(tmp)
        db_url = db_url or f"sqlite:///{tmp_path / 'liftsim.db'}"
        full_env = dict(os.environ)
        full_env.update(TEST_ENV)
        full_env.update({
            "LIFTSIM_DATABASE_URL": db_url,
            "LIFTSIM_API_KEYS": api_keys,
            "LIFTSIM_FRONTEND_DIST": full_env.get("LIFTSIM_FRONTEND_DIST", str(REPO / "frontend" / "dist")),
            "PYTHONPATH": os.pathsep.join(filter(None, [str(TESTS), full_env.get("PYTHONPATH")])),
            "PYTHONUNBUFFERED": "1",
        })
        full_env.update(env or {})
        (tmp_path / "logs").mkdir()
        svc = LiveService(db_url, full_env, tmp_path / "logs", free_port())
        subprocess.run(liftsim_cmd("migrate"), env=full_env, check=True, cwd=REPO, capture_output=True)
        try:
            if serve:
                svc.start_api()
            for _ in range(n_workers):
                svc.start_worker()
            yield svc
        except BaseException:
            sys.stderr.write(svc.logs())
            raise
        finally:
            svc.stop()


@contextlib.asynccontextmanager
async def open_event_streams(base: str, key: str, job_ids: list[str], keepalive: int = 0):
    """Open one event stream per job id (status line and first event read) and hold them all
    open; yields (the client, for more requests; the streams' responses)."""
    limits = httpx.Limits(max_connections=len(job_ids) + 10, max_keepalive_connections=keepalive)
    async with httpx.AsyncClient(base_url=base, headers={"X-API-Key": key}, timeout=60, limits=limits) as http:
        async with contextlib.AsyncExitStack() as stack:
            readers = []  # a line iterator dropped half-read closes its response: keep them all

            async def one(job_id: str) -> httpx.Response:
                resp = await stack.enter_async_context(http.stream("GET", f"/api/v1/jobs/{job_id}/events"))
                if resp.status_code == 200:
                    lines = resp.aiter_lines()
                    readers.append(lines)
                    while not (await lines.__anext__()).startswith("data: "):
                        pass
                return resp
            responses = []
            for chunk in range(0, len(job_ids), 50):  # open in chunks: the server's backlog is finite
                responses += await asyncio.gather(*(one(j) for j in job_ids[chunk:chunk + 50]))
            yield http, responses


@contextlib.contextmanager
def chromium_page(width: int = 1400, height: int = 1000):
    """Debian's Chromium, one page at `width`×`height`; yields (page, the page errors seen)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": width, "height": height})
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            yield page, errors
        finally:
            browser.close()
