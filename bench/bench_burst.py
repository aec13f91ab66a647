"""One user's burst of heavy GETs against a live service, while /health and another user are watched.

    .venv/bin/python bench/bench_burst.py              # SQLite, one worker
    .venv/bin/python bench/bench_burst.py --data 150 --feasibility 120

Starts `liftsim serve` and one `liftsim worker` (tests/_live.py) with two API keys. User A uploads
a recording resampled to --samples samples (from bench/data/millard2017/stoop1.json) and the
stoop itself, then sends --data concurrent GET /measurements/{id}/data of the long one and
--feasibility concurrent GET /measurements/{id}/feasibility of the stoop, all at once. Meanwhile
GET /health is polled every 50 ms and user B lists its jobs (GET /jobs) every 200 ms.
Prints the burst's status counts (5xx must be 0; a 429 is the per-user limit answering), and
p50/p99/max latency of /health and of user B. Targets: /health p99 <= 100 ms and max <= 1 s,
user B p99 <= 500 ms. Only 127.0.0.1 is contacted.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import multiprocessing
import secrets
import statistics
import sys
import time
from collections import Counter
from pathlib import Path

import httpx
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from _live import live_service  # noqa: E402
import figures  # noqa: E402  (bench/, the script's own directory)

STOOP = ROOT / "bench" / "data" / "millard2017" / "stoop1.json"


def resampled(doc: dict, n: int) -> dict:
    """The recording on n samples over the same span (linear interpolation of every series)."""
    t = np.asarray(doc["t_s"])
    t_new = np.linspace(t[0], t[-1], n)

    def series(values):
        a = np.asarray(values, dtype=float)
        cols = a.reshape(len(t), -1)
        out = np.column_stack([np.interp(t_new, t, c) for c in cols.T])
        return np.round(out.reshape((n, *a.shape[1:])), 5).tolist()

    out = {**doc, "name": f"{doc['name']} ({n} samples)", "t_s": np.round(t_new, 6).tolist()}
    out["points"] = {k: series(v) for k, v in doc["points"].items()}
    for key in ("box_com", "grf_N", "cop_x_m"):
        if doc.get(key) is not None:
            out[key] = series(doc[key])
    if doc.get("reference_series"):
        out["reference_series"] = {k: series(v) for k, v in doc["reference_series"].items()}
    return out


def pct(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


async def poll(client: httpx.AsyncClient, path: str, every_s: float, stop: asyncio.Event, out: list, codes: Counter):
    while not stop.is_set():
        t0 = time.perf_counter()
        try:
            r = await client.get(path)
            codes[r.status_code] += 1
        except httpx.HTTPError as exc:
            codes[type(exc).__name__] += 1
        out.append(time.perf_counter() - t0)
        await asyncio.sleep(max(0.0, every_s - (time.perf_counter() - t0)))


def watcher_process(base: str, key_b: str, started, done, results) -> None:
    """The watchers in a process of their own: the burst's client (which receives hundreds of
    megabytes) must not delay them, or its own delay would be measured as the service's."""
    results.put(asyncio.run(_watch_until(base, key_b, started, done)))


async def _watch_until(base: str, key_b: str, started, done) -> dict:
    b = httpx.AsyncClient(base_url=base, headers={"X-API-Key": key_b}, timeout=120)
    h = httpx.AsyncClient(base_url=base, timeout=120)
    stop = asyncio.Event()
    health_s, other_s, health_codes, other_codes = [], [], Counter(), Counter()
    watchers = [asyncio.create_task(poll(h, "/api/v1/health", 0.05, stop, health_s, health_codes)),
                asyncio.create_task(poll(b, "/api/v1/jobs", 0.2, stop, other_s, other_codes))]
    started.set()
    while not done.is_set():
        await asyncio.sleep(0.05)
    stop.set()
    await asyncio.gather(*watchers)
    await b.aclose()
    await h.aclose()
    return {"health_s": health_s, "other_s": other_s, "health_codes": dict(health_codes), "other_codes": dict(other_codes)}


async def burst(base: str, key_a: str, long_id: str, stoop_id: str, n_data: int, n_feas: int) -> dict:
    limits = httpx.Limits(max_connections=n_data + n_feas + 10, max_keepalive_connections=n_data + n_feas + 10)
    codes: Counter = Counter()
    async with httpx.AsyncClient(base_url=base, headers={"X-API-Key": key_a}, timeout=120, limits=limits) as a:
        async def one(path: str):
            try:
                r = await a.get(path)
                codes[(path.rsplit("/", 1)[1], r.status_code)] += 1
            except httpx.HTTPError as exc:
                codes[(path.rsplit("/", 1)[1], type(exc).__name__)] += 1

        t0 = time.perf_counter()
        await asyncio.gather(*[one(f"/api/v1/measurements/{long_id}/data") for _ in range(n_data)],
                             *[one(f"/api/v1/measurements/{stoop_id}/feasibility") for _ in range(n_feas)])
    return {"codes": codes, "burst_s": time.perf_counter() - t0}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", type=int, default=150, help="concurrent GET .../data of the long recording")
    ap.add_argument("--feasibility", type=int, default=120, help="concurrent GET .../feasibility of the stoop")
    ap.add_argument("--samples", type=int, default=6400)
    args = ap.parse_args()
    key_a, key_b = secrets.token_urlsafe(16), secrets.token_urlsafe(16)
    stoop = json.loads(STOOP.read_text())
    env = {"LIFTSIM_MAX_BODY_BYTES": "20000000"}  # the long recording is a few MB
    with live_service(n_workers=1, api_keys=f"alice:{key_a},bob:{key_b}", env=env) as svc:
        with svc.client(key_a) as c:
            long_doc = resampled(stoop, args.samples)
            r = c.post("/api/v1/measurements", json=long_doc)
            assert r.status_code == 201, r.text
            long_id = r.json()["id"]
            r = c.post("/api/v1/measurements", json=stoop)
            assert r.status_code == 201, r.text
            stoop_id = r.json()["id"]
            size = len(c.get(f"/api/v1/measurements/{long_id}/data").content)
        with svc.client(key_b) as c:
            assert c.get("/api/v1/jobs").status_code == 200
        ctx = multiprocessing.get_context("spawn")
        started, done, results = ctx.Event(), ctx.Event(), ctx.Queue()
        watcher = ctx.Process(target=watcher_process, args=(svc.base_url, key_b, started, done, results))
        watcher.start()
        started.wait(60)
        time.sleep(1.0)  # a baseline before the burst
        out = asyncio.run(burst(svc.base_url, key_a, long_id, stoop_id, args.data, args.feasibility))
        time.sleep(1.0)
        done.set()
        out.update(results.get(timeout=60))
        watcher.join(10)
    codes = out["codes"]
    n_5xx = sum(n for (route, code), n in codes.items() if not isinstance(code, int) or code >= 500)
    print(f"burst of user A: {args.data} x /data ({args.samples} samples, {size / 1e6:.2f} MB) + "
          f"{args.feasibility} x /feasibility, sent at once, all answered in {out['burst_s']:.1f} s")
    for (route, code), n in sorted(codes.items(), key=str):
        print(f"  {route:12s} {code}: {n}")
    print(f"  5xx or transport errors: {n_5xx}")
    summary = {"n_5xx": n_5xx, "burst": {f"{r} {c}": n for (r, c), n in codes.items()},
               "health_codes": out["health_codes"], "other_codes": out["other_codes"]}
    for label, xs, cc, target in (("/health", out["health_s"], out["health_codes"], "p99 <= 100 ms, max <= 1000 ms"),
                                  ("user B GET /jobs", out["other_s"], out["other_codes"], "p99 <= 500 ms")):
        ms = [x * 1000 for x in xs]
        print(f"{label:18s} n={len(ms):4d}  p50 {statistics.median(ms):7.1f} ms  p99 {pct(ms, 99):7.1f} ms  "
              f"max {max(ms):7.1f} ms  codes {dict(cc)}   (target {target})")
        summary[label] = {"p50_ms": statistics.median(ms), "p99_ms": pct(ms, 99), "max_ms": max(ms)}
    print("RESULT " + json.dumps(summary))


if __name__ == "__main__":
    figures.run(main, "burst", "One user's burst of heavy GETs",
                         "/health and another user watched during the burst (docs/benchmarks.md).")
