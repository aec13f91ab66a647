"""A calibration as a job on a live service against the serial CLI, on the Millard 2017 stoops
(docs/measurements.md, "Calibration"; docs/api.md, "Calibrations").

    .venv/bin/python bench/bench_calibration_job.py [--database-url URL] [--workers 2] [--max-evals 40]

1. Starts the API and `--workers` workers (the settings of a deployment: 30 s lease, 5 s
   heartbeat), uploads the three stoops, POSTs a calibration and follows its progress; prints
   the wall time from the POST to its end and the driver's own (started → finished).
2. Runs `liftsim calibrate` on the same three files, serial (one process), and prints its wall time.
3. Says whether both fits tried the same weights with the same losses (the history).
The load average is printed before and after each. No assertions: the tests
(tests/calibrate/test_calibration_job.py) hold the equality.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx
import figures  # noqa: E402  (bench/, the script's own directory)

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))
STOOPS = [REPO / "bench" / "data" / "millard2017" / f"stoop{n}.json" for n in (1, 2, 3)]
# the workers keep this process's priority (no worker_nice of their own), so they and the serial
# CLI compete alike with whatever else runs on the machine
DEPLOYMENT = {"LIFTSIM_LEASE_SECONDS": "30", "LIFTSIM_HEARTBEAT_SECONDS": "5", "LIFTSIM_POLL_SECONDS": "0.5",
              "LIFTSIM_PROGRESS_MIN_INTERVAL_S": "0.25", "LIFTSIM_WORKER_NICE": "0"}


def _load() -> str:
    return "%.1f %.1f %.1f" % os.getloadavg()


def _t(value: str) -> dt.datetime:
    return dt.datetime.fromisoformat(value.removesuffix("Z"))


def as_job(db_url: str | None, workers: int, max_evals: int, logs: str | None = None) -> dict:
    from _live import live_service

    with live_service(db_url, n_workers=workers, env=DEPLOYMENT) as svc, httpx.Client(base_url=svc.base_url, timeout=300) as c:
        ids = [c.post(f"/api/v1/measurements?name={p.stem}", content=p.read_bytes(),
                      headers={"Content-Type": "application/json"}).raise_for_status().json()["id"] for p in STOOPS]
        print(f"job: {workers} worker(s), idle poll {DEPLOYMENT['LIFTSIM_POLL_SECONDS']} s, load average {_load()}",
          flush=True)
        t0 = time.monotonic()
        cal = c.post("/api/v1/calibrations", json={"measurement_ids": ids, "max_evals": max_evals}).raise_for_status().json()
        last = None
        while True:
            body = c.get(cal["links"]["self"]).raise_for_status().json()
            p = body["progress"]
            if p and p["evaluations_done"] != last:
                last = p["evaluations_done"]
                print(f"  evaluation {p['evaluations_done']}/{p['evaluations_max']}  best {p['best_loss_deg']:.2f}°  "
                      f"{p['elapsed_s']:.0f} s, ≤ {p['eta_s']:.0f} s left", flush=True)
            if body["status"] not in ("queued", "running"):
                break
            time.sleep(0.5)
        wall = time.monotonic() - t0
        if logs:
            Path(logs).write_text(svc.logs(None))
    print(f"job: {body['status']}, wall {wall:.1f} s from the POST, driver "
          f"{(_t(body['finished_at']) - _t(body['started_at'])).total_seconds():.1f} s; load average {_load()}")
    return {"wall_s": wall, "fit": body["result"]["fit"] if body["result"] else None, "error": body["error"]}


def serial_cli(max_evals: int) -> dict:
    print(f"serial CLI: load average {_load()}", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "fit.json"
        t0 = time.monotonic()
        subprocess.run([sys.executable, "-m", "liftsim.cli", "calibrate", *map(str, STOOPS), "--max-evals", str(max_evals),
                        "-o", str(out)], check=False, cwd=REPO)
        wall = time.monotonic() - t0
        fit = json.loads(out.read_text())["fit"]
    print(f"serial CLI: wall {wall:.1f} s (process), fit {fit['wall_time_s']:.1f} s; load average {_load()}")
    return {"wall_s": wall, "fit": fit}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--database-url", default=None, help="default: a temporary SQLite file")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--max-evals", type=int, default=40)
    ap.add_argument("--poll-seconds", type=float, default=0.5, help="an idle worker's sleep between claims")
    ap.add_argument("--no-serial", action="store_true", help="only the job")
    ap.add_argument("--logs", help="write the service's logs (API, workers) to this file")
    args = ap.parse_args()
    DEPLOYMENT["LIFTSIM_POLL_SECONDS"] = str(args.poll_seconds)
    job = as_job(args.database_url, args.workers, args.max_evals, args.logs)
    if args.no_serial:
        return 0
    cli = serial_cli(args.max_evals)
    if job["fit"] is None:
        print(f"the job did not succeed: {job['error']}")
        return 1
    same = [(h["log10_weights"], h["loss_deg"], h["failed"]) for h in job["fit"]["history"]] == \
        [(h["log10_weights"], h["loss_deg"], h["failed"]) for h in cli["fit"]["history"]]
    print(f"{len(job['fit']['history'])} evaluations, {job['fit']['inner_solves']} inner solves; same history as the "
          f"serial CLI: {same}; loss {job['fit']['start_loss_deg']:.2f} -> {job['fit']['loss_deg']:.2f}°; "
          f"job/serial wall {job['wall_s'] / cli['wall_s']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(figures.run(main, "calibration_job", "A calibration as a job against the serial CLI",
                         "The Millard stoops on a live service (docs/benchmarks.md)."))
