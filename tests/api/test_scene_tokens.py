"""Scene tokens open exactly the jobs they name: a job's own token (links.scene) opens its
scene.viser only; a compare scene opened without a key needs the pair token minted by
compare-scene-link for that job and that ghost."""

from __future__ import annotations

from urllib.parse import parse_qs, urlsplit

import pytest

from liftsim.db import queue
from liftsim.db.engine import write_session
from liftsim.problem.task import SEED_TASK

KEYS = "alice:alice-secret-key,bob:bob-secret-key"
ALICE, BOB = {"X-API-Key": "alice-secret-key"}, {"X-API-Key": "bob-secret-key"}
SCENE_BYTES = b"stored viser recording"


@pytest.fixture(scope="module")
def jobs(tmp_path_factory):
    """alice's jobs A and B with solved results (and a stored scene), bob's job C."""
    from fastapi.testclient import TestClient

    from liftsim.api.app import create_app
    from liftsim.db.migrate import upgrade
    from liftsim.settings import Settings
    from liftsim.solve import solve_task
    from liftsim.worker.child import to_json

    url = f"sqlite:///{tmp_path_factory.mktemp('tokens') / 'liftsim.db'}"
    upgrade(url)
    app = create_app(Settings(_env_file=None, database_url=url, api_keys=KEYS, frontend_dist="/nonexistent"), static=False)
    with TestClient(app) as c:
        lighter = {**SEED_TASK, "name": "lighter", "box": {**SEED_TASK["box"], "mass": 4.0}}
        ids = [c.post("/api/v1/jobs", json=t, headers=h).json()["id"] for t, h in ((SEED_TASK, ALICE), (lighter, ALICE), (SEED_TASK, BOB))]
        solved = {}
        while (claim := _claim(url)) is not None:
            key = claim.task["box"]["mass"]
            solved[key] = solved.get(key) or to_json(solve_task(claim.task))
            with write_session(url) as s:
                assert queue.complete(s, claim.job_id, claim.token, solved[key], SCENE_BYTES)
        yield c, app, ids


def _claim(url):
    with write_session(url) as s:
        return queue.claim(s, "test-worker", 60)


def _token(link: str) -> str:
    return parse_qs(urlsplit(link).query)["token"][0]


def test_every_route_taking_a_token_is_covered_here(jobs):
    _, app, _ = jobs
    taking = {path for path, item in app.openapi()["paths"].items() for op in item.values()
              if any(p["name"] == "token" and p["in"] == "query" for p in op.get("parameters", []))}
    assert taking == {"/api/v1/jobs/{job_id}/scene.viser", "/api/v1/jobs/{job_id}/compare-scene.viser"}


def test_a_jobs_own_token_opens_its_scene_and_nothing_else(jobs):
    c, _, (a, b, other) = jobs
    token_a = _token(c.get(f"/api/v1/jobs/{a}", headers=ALICE).json()["links"]["scene"])
    r = c.get(f"/api/v1/jobs/{a}/scene.viser", params={"token": token_a})
    assert r.status_code == 200 and r.content == SCENE_BYTES
    assert c.get(f"/api/v1/jobs/{b}/scene.viser", params={"token": token_a}).status_code == 401
    assert c.get(f"/api/v1/jobs/{other}/scene.viser", params={"token": token_a}).status_code == 401
    # the defect: A's token drew job B as the ghost of A's compare scene
    r = c.get(f"/api/v1/jobs/{a}/compare-scene.viser", params={"ghost": b, "token": token_a})
    assert r.status_code == 401 and r.headers["content-type"].startswith("application/problem+json")


def test_a_pair_token_opens_that_pair_only(jobs):
    c, _, (a, b, other) = jobs
    link = c.get(f"/api/v1/jobs/{a}/compare-scene-link", params={"ghost": b}, headers=ALICE)
    assert link.status_code == 200, link.text
    scene = link.json()["scene"]
    assert link.json()["viewer"].startswith("/viser/?playbackPath=")
    r = c.get(scene)  # no key: the viser client fetches it by itself
    assert r.status_code == 200 and r.content[:1] and r.headers["content-type"] == "application/octet-stream"
    pair = _token(scene)
    assert c.get(f"/api/v1/jobs/{a}/scene.viser", params={"token": pair}).status_code == 401
    assert c.get(f"/api/v1/jobs/{b}/scene.viser", params={"token": pair}).status_code == 401
    assert c.get(f"/api/v1/jobs/{b}/compare-scene.viser", params={"ghost": a, "token": pair}).status_code == 401
    assert c.get(f"/api/v1/jobs/{a}/compare-scene.viser", params={"ghost": other, "token": pair}).status_code == 401


def test_the_key_still_opens_a_ghost_of_ones_own_and_only_ones_own(jobs):
    c, _, (a, b, other) = jobs
    assert c.get(f"/api/v1/jobs/{a}/compare-scene.viser", params={"ghost": b}, headers=ALICE).status_code == 200
    assert c.get(f"/api/v1/jobs/{a}/compare-scene.viser", params={"ghost": other}, headers=ALICE).status_code == 404
    assert c.get(f"/api/v1/jobs/{a}/compare-scene-link", params={"ghost": other}, headers=ALICE).status_code == 404
    assert c.get(f"/api/v1/jobs/{a}/compare-scene-link", params={"ghost": b}, headers=BOB).status_code == 404
    assert c.get(f"/api/v1/jobs/{a}/compare-scene-link", params={"ghost": b}).status_code == 401
