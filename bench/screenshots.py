"""The docs' screenshots, taken by a person who then looks at them (`make screenshots`).

    .venv/bin/python bench/screenshots.py              # writes docs/screenshot-result.png, docs/screenshot-scene.png
    .venv/bin/python bench/screenshots.py --out /tmp/shots [--task task.json]

Starts the real service (`liftsim serve` and one worker on a temporary SQLite database,
tests/_live.py), submits the seed lift, and drives Debian's Chromium headless (Playwright):
the result view at 1280×800 (docs/frontend.md, README) and the result view's 3D scene at
1400×1000, both with playback paused on a still posture. `--task`: another task (JSON) instead
of the seed lift, to look at its result and scene. Tests never write these files; this
script is the only thing that does.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from _live import CHROMIUM_ARGS, live_service  # noqa: E402

from liftsim.problem.task import SEED_TASK  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
WAIT_MS = 90_000  # a page action's wait: the machine may be busy


def _still_scene(page) -> None:
    """Dismiss the headless software-WebGL notice and pause the player on a still frame."""
    frame = page.frame_locator("#scene-frame")
    frame.locator("input.mantine-NumberInput-input").wait_for(timeout=60_000)  # the player has the file
    close = frame.locator(".mantine-Notification-closeButton")
    if close.count():  # clicked by its handler: the notice may sit outside the frame's scroll area
        close.first.dispatch_event("click")
    pause = frame.locator("button:has(svg.tabler-icon-player-pause-filled)")
    if pause.count():
        pause.first.dispatch_event("click")
    page.evaluate("window.scrollTo(0, 0)")
    page.mouse.move(5, 5)
    page.wait_for_timeout(1500)


def take(out: Path, task: dict = SEED_TASK) -> list[Path]:
    from playwright.sync_api import sync_playwright

    if not (ROOT / "frontend" / "dist" / "index.html").is_file():
        sys.exit("frontend/dist is missing: run `make setup` first")
    out.mkdir(parents=True, exist_ok=True)
    written = []
    with live_service(n_workers=1) as svc, sync_playwright() as p:
        with httpx.Client(base_url=svc.base_url, timeout=60) as c:
            job = svc.wait_for_job(c.post("/api/v1/jobs", json=task).raise_for_status().json()["id"])
        if job["status"] != "succeeded":
            sys.exit(f"the task did not solve: {job['status']} {job.get('error')}")
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            page.set_default_timeout(WAIT_MS)
            page.goto(f"{svc.base_url}/#/jobs/{job['id']}")
            page.wait_for_function("document.body.dataset.resultReady", timeout=120_000)
            _still_scene(page)
            written.append(out / "screenshot-result.png")
            page.screenshot(path=str(written[-1]))
            page.close()

            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.set_default_timeout(WAIT_MS)
            page.goto(f"{svc.base_url}/#/jobs/{job['id']}")
            page.wait_for_function("document.body.dataset.resultReady", timeout=120_000)
            page.wait_for_selector("#scene-legend")
            _still_scene(page)
            frame, host = page.locator("#scene-frame").bounding_box(), page.locator("#scene-host").bounding_box()
            written.append(out / "screenshot-scene.png")
            page.screenshot(path=str(written[-1]), clip={"x": frame["x"] - 8, "y": frame["y"] - 8, "width": frame["width"] + 16,
                                                         "height": host["y"] + host["height"] - frame["y"] + 12})
        finally:
            browser.close()
    return written


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs", help="folder to write the PNGs to (default docs/)")
    ap.add_argument("--task", type=Path, help="a task JSON file (default: the seed lift)")
    a = ap.parse_args()
    for path in take(a.out, json.loads(a.task.read_text()) if a.task else SEED_TASK):
        print(f"wrote {path}: look at it before committing")


if __name__ == "__main__":
    main()
