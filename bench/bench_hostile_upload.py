"""/health latency while uploads are parsed: 20 uploads of about 1 MB and one hostile C3D (2 kB
declaring 1.5 million frames and no markers) in flight at once, against a live `liftsim serve`.

    .venv/bin/python bench/bench_hostile_upload.py                 # 3 rounds
    .venv/bin/python bench/bench_hostile_upload.py --rounds 5 --uploads 20

A poller, in a process of its own, GETs /api/v1/health every --health-interval seconds on a fixed
clock (open loop: a slow answer shows as latency) from before the first upload of a round until
its last answer. Prints
the health p50/p99/max, the uploads' p50/max and the hostile C3D's status and answer time.
Only 127.0.0.0/8 is contacted.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import multiprocessing as mp
import os
import statistics
import sys
import time
from pathlib import Path

import httpx
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "tests" / "hardening"))
sys.path.insert(0, str(ROOT / "bench"))

from _hostile_c3d import hostile_c3d  # noqa: E402
from _live import TEST_ENV, live_service  # noqa: E402
from bench_load import _pct, _require_loopback  # noqa: E402
import figures  # noqa: E402  (bench/, the script's own directory)

STOOP1 = ROOT / "bench" / "data" / "millard2017" / "stoop1.json"
KEY = "bench-key-0123456789"


def upload_body(target_bytes: int) -> bytes:
    """stoop1 resampled onto as many samples as make about `target_bytes` of JSON."""
    d = json.loads(STOOP1.read_text())
    d.pop("reference_series", None)
    t = np.asarray(d["t_s"])
    n = len(t)  # refined: bytes per sample of the resampled document
    for _ in range(3):
        body = _resampled(d, t, n)
        per_row = len(body) / n
        n = max(3, int(target_bytes / per_row))
    return _resampled(d, t, n)


def _resampled(d: dict, t: np.ndarray, n: int) -> bytes:
    fine = np.linspace(t[0], t[-1], n)

    def res(series):
        a = np.asarray(series, dtype=float)
        out = np.interp(fine, t, a) if a.ndim == 1 else np.stack([np.interp(fine, t, a[:, k]) for k in range(a.shape[1])], 1)
        return np.round(out, 5).tolist()

    out = {**d, "t_s": np.round(fine, 6).tolist(), "points": {k: res(v) for k, v in d["points"].items()},
           **{k: res(d[k]) for k in ("box_com", "grf_N", "cop_x_m") if k in d}}
    return json.dumps(out, separators=(",", ":")).encode()


async def _poll(base: str, interval_s: float, stop) -> tuple[list[float], list[str]]:
    """GET /health every `interval_s` on a fixed clock (open loop) until `stop` is set."""
    health: list[float] = []
    errors: list[str] = []
    async with httpx.AsyncClient(base_url=base, timeout=120, limits=httpx.Limits(max_connections=40, keepalive_expiry=2.0)) as http:

        async def probe():
            t0 = time.perf_counter()
            try:
                r = await http.get("/api/v1/health")
            except httpx.HTTPError as exc:
                errors.append(repr(exc))
                return
            health.append(time.perf_counter() - t0)
            if r.status_code != 200:
                errors.append(f"{r.status_code} {r.text[:100]}")

        tasks, next_t = [], time.perf_counter()
        while not stop.is_set():
            tasks.append(asyncio.create_task(probe()))
            next_t += interval_s
            await asyncio.sleep(max(0.0, next_t - time.perf_counter()))
        await asyncio.gather(*tasks)
    return health, errors


def poller_process(base: str, interval_s: float, stop, out) -> None:
    """The health poller in a process of its own, so the uploads' client work never delays a probe."""
    out.put(asyncio.run(_poll(base, interval_s, stop)))


async def one_round(base: str, body: bytes, n_uploads: int, interval_s: float) -> dict:
    ctx = mp.get_context("spawn")
    stop, out = ctx.Event(), ctx.Queue()
    poller = ctx.Process(target=poller_process, args=(base, interval_s, stop, out))
    poller.start()
    # idle connections expire before uvicorn's 5 s keep-alive does, so none is reused as the server closes it
    limits = httpx.Limits(max_connections=n_uploads + 10, keepalive_expiry=2.0)
    async with httpx.AsyncClient(base_url=base, headers={"X-API-Key": KEY}, timeout=120, limits=limits) as http:

        async def upload(content: bytes, fmt: str):
            t0 = time.perf_counter()
            r = await http.post(f"/api/v1/measurements?format={fmt}", content=content,
                                headers={"Content-Type": "application/octet-stream"})
            return r, time.perf_counter() - t0

        await asyncio.sleep(1.0)  # the poller's own start
        results = await asyncio.gather(upload(hostile_c3d(), "c3d"), *(upload(body, "json") for _ in range(n_uploads)))
        stop.set()
        health, errors = out.get()
        poller.join()
        for r in (await http.get("/api/v1/measurements?limit=100")).json()["data"]:
            await http.delete(f"/api/v1/measurements/{r['id']}")  # keep within the per-user quota
    (hostile, hostile_s), uploads = results[0], results[1:]
    bad = [r.status_code for r, _ in uploads if r.status_code != 201]
    return {"health": health, "health_errors": errors, "uploads_s": [s for _, s in uploads], "bad_uploads": bad,
            "hostile_status": hostile.status_code, "hostile_s": hostile_s,
            "hostile_reason": (hostile.json().get("errors") or [{}])[0].get("message", "")[:100]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--uploads", type=int, default=20)
    ap.add_argument("--upload-bytes", type=int, default=950_000, help="under the default 1 MB body limit")
    ap.add_argument("--health-interval", type=float, default=0.02)
    args = ap.parse_args()
    body = upload_body(args.upload_bytes)
    env = {**TEST_ENV, "LIFTSIM_MAX_MEASUREMENTS_PER_USER": "1000"}
    with live_service(None, n_workers=0, env=env, api_keys=f"bench:{KEY}") as svc:
        _require_loopback(svc.base_url)
        with httpx.Client(base_url=svc.base_url, headers={"X-API-Key": KEY}, timeout=120) as c:  # spawns the parsers
            r = c.post("/api/v1/measurements", content=body, headers={"Content-Type": "application/json"})
            assert r.status_code == 201, r.text
            n_samples = r.json()["n_samples"]
            c.delete(r.json()["links"]["self"])
        rounds = [asyncio.run(one_round(svc.base_url, body, args.uploads, args.health_interval)) for _ in range(args.rounds)]
    health = [x for r in rounds for x in r["health"]]
    uploads = [x for r in rounds for x in r["uploads_s"]]
    print(f"{args.rounds} rounds: {args.uploads} uploads of {len(body) / 1e6:.2f} MB ({n_samples} samples) "
          f"+ 1 hostile C3D ({len(hostile_c3d())} B) each; cpus {os.cpu_count()}, load {os.getloadavg()[0]:.1f}")
    print(f"/health: n={len(health)} p50 {1e3 * statistics.median(health):.1f} ms, p99 {1e3 * _pct(health, 99):.1f} ms, "
          f"max {1e3 * max(health):.1f} ms; errors {sum(len(r['health_errors']) for r in rounds)} "
          f"{[e for r in rounds for e in r['health_errors']][:3]}")
    print(f"uploads: p50 {statistics.median(uploads):.2f} s, max {max(uploads):.2f} s, "
          f"not 201: {[c for r in rounds for c in r['bad_uploads']]}")
    for i, r in enumerate(rounds):
        print(f"hostile C3D round {i + 1}: {r['hostile_status']} in {1e3 * r['hostile_s']:.0f} ms ({r['hostile_reason']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(figures.run(main, "hostile_upload", "/health while uploads are parsed",
                         "Uploads of about 1 MB and one hostile C3D in flight at once (docs/benchmarks.md)."))
