"""Size, recording time and browser load time of the 3D scene (`liftsim.scene.record_scene`).

    .venv/bin/python bench/bench_scene.py            # seed lift; 5 recordings, 3 browser loads

Solves the seed task once, then records its scene (and the scene with a second result as a
ghost, as GET /jobs/{id}/compare-scene.viser does) --repeats times, and loads the recording in
viser's static client in Debian's headless Chromium --loads times, served from loopback: load
time = from navigation until the player's timeline field exists (viser has read and started the
file). Prints the size and the medians. Only 127.0.0.1 is ever contacted.

Goal: the scene stays small (well under 100 kB for the 121-sample seed lift) and loads in about
a second on this machine.
"""

from __future__ import annotations

import argparse
import copy
import functools
import http.server
import statistics
import threading
import time
from pathlib import Path

import viser

from liftsim.problem.task import SEED_TASK
from liftsim.scene import record_scene
from liftsim.scene.ghost import ghost_from_result
from liftsim.solve import solve_task
import figures  # noqa: E402  (bench/, the script's own directory)

ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
        "--disable-sync", "--no-first-run"]


def _serve(folder: Path) -> tuple[http.server.ThreadingHTTPServer, int]:
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(folder))
    handler.log_message = lambda *a, **k: None  # type: ignore[method-assign]
    srv = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    return srv, srv.server_address[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--loads", type=int, default=3)
    args = ap.parse_args()

    result = solve_task(SEED_TASK)
    other = solve_task({**copy.deepcopy(SEED_TASK), "box": {**SEED_TASK["box"], "mass": 4.0}})
    times, ghost_times = [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        data = record_scene(result)
        times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        ghosted = record_scene(result, ghost=ghost_from_result(other))
        ghost_times.append(time.perf_counter() - t0)
    n = len(result["trajectory"]["t"])
    print(f"scene of the seed lift ({n} samples): {len(data) / 1000:.1f} kB; with a ghost: {len(ghosted) / 1000:.1f} kB")
    print(f"record_scene: median {statistics.median(times):.3f} s; with a ghost: median {statistics.median(ghost_times):.3f} s "
          f"({args.repeats} runs)")

    import tempfile

    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "viser").mkdir()
        (folder / "viser" / "index.html").write_bytes((Path(viser.__file__).parent / "client" / "build" / "index.html").read_bytes())
        (folder / "scene.viser").write_bytes(data)
        srv, port = _serve(folder)
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=ARGS)
                loads = []
                try:
                    for _ in range(args.loads):
                        page = browser.new_page(viewport={"width": 640, "height": 480})
                        t0 = time.perf_counter()
                        page.goto(f"http://127.0.0.1:{port}/viser/?playbackPath=/scene.viser")
                        page.wait_for_selector("input.mantine-NumberInput-input", timeout=60_000)
                        loads.append(time.perf_counter() - t0)
                        page.close()
                finally:
                    browser.close()
        finally:
            srv.shutdown()
    print(f"browser load (navigation -> playing): median {statistics.median(loads):.2f} s "
          f"(min {min(loads):.2f}, max {max(loads):.2f}; {args.loads} loads, headless Chromium, software WebGL)")


if __name__ == "__main__":
    figures.run(main, "scene", "The 3D scene: size, recording and load time",
                         "The seed lift's scene, with and without a ghost (docs/benchmarks.md).")
