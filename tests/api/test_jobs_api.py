"""The jobs API in-process (no worker): every input rule answers problem+json naming the field."""

from __future__ import annotations

import json

import pytest

from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK, normalise_task

PROBLEM = "application/problem+json"


def _problem(r, status: int) -> dict:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith(PROBLEM)
    body = r.json()
    assert body["status"] == status and body["title"] and body["type"] == "about:blank"
    return body


def _fields(body: dict) -> set[str]:
    return {e["field"] for e in body["errors"]}


def _post_raw(client, text: str, **headers):
    return client.post("/api/v1/jobs", content=text.encode(), headers={"content-type": "application/json", **headers})


def test_submit_returns_202_location_and_normalised_task(client):
    r = client.post("/api/v1/jobs", json={k: SEED_TASK[k] for k in ("box", "start", "end", "duration")})
    assert r.status_code == 202
    job = r.json()
    assert r.headers["location"] == f"/api/v1/jobs/{job['id']}"
    assert job["status"] == "queued" and job["attempts"] == 0 and job["has_result"] is False
    assert job["task"]["objective"] == "human_lift" and job["task"]["transcription"] == {"kind": "paper", "limit_checks": "adaptive"}
    assert job["task"]["preset"] == "default" and job["task"]["ranges"] == "lifting"
    assert job["task"]["subject"] == {"stature_m": 1.70, "mass_kg": 65.0, "table": "de_leva_1996"}
    assert job["task"]["ergonomics"]["coupling"] == "good"  # defaults filled in
    got = client.get(r.headers["location"]).json()
    assert got["id"] == job["id"] and got["task"] == job["task"]


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"box": {"depth": 0.37, "height": 0.365, "mass": -1}}, "box.mass"),
        ({"box": {"depth": 0, "height": 0.365, "mass": 9}}, "box.depth"),
        ({"duration": 0}, "duration"),
        ({"duration": -1.2}, "duration"),
        ({"objective": "fastest"}, "objective"),
        ({"transcription": {"kind": "shooting"}}, "transcription.kind"),
        ({"subject": {"stature_m": 3.0, "mass_kg": 70}}, "subject.stature_m"),
        ({"start": {"x": 0.49}}, "start.y"),
        ({"colour": "red"}, "colour"),
    ],
)
def test_invalid_field_is_named(client, change, field):
    body = _problem(client.post("/api/v1/jobs", json={**SEED_TASK, **change}), 422)
    assert field in _fields(body), body
    assert all(e["message"] for e in body["errors"])


@pytest.mark.parametrize(("literal", "field"), [("NaN", "box.mass"), ("Infinity", "duration"), ("1e999", "start.x")])
def test_non_finite_numbers_are_refused(client, literal, field):
    text = json.dumps(SEED_TASK)
    section, key = field.split(".") if "." in field else (None, field)
    task = json.loads(text)
    (task[section] if section else task)[key] = "@@"
    body = _problem(_post_raw(client, json.dumps(task).replace('"@@"', literal)), 422)
    assert field in _fields(body)


def test_missing_required_fields_and_bad_json(client):
    body = _problem(client.post("/api/v1/jobs", json={"name": "x"}), 422)
    assert {"box", "start", "end", "duration"} <= _fields(body)
    body = _problem(_post_raw(client, '{"box": '), 422)
    assert body["errors"]


def test_unreachable_target_is_refused_before_queueing(client):
    body = _problem(client.post("/api/v1/jobs", json={**SEED_TASK, "end": {"x": 2.5, "y": 2.5}}), 422)
    assert _fields(body) == {"end"} and "reach" in body["detail"]
    body = _problem(client.post("/api/v1/jobs", json={**SEED_TASK, "start": {"x": 0.4, "y": -1.0}}), 422)
    assert _fields(body) == {"start"}
    assert client.get("/api/v1/jobs").json()["count"] == 0


def test_unknown_job_is_404_everywhere(client):
    missing = "00000000-0000-0000-0000-000000000000"
    for method, path in [("GET", ""), ("GET", "/result"), ("GET", "/scene.viser"), ("GET", "/events"), ("POST", "/cancel")]:
        body = _problem(client.request(method, f"/api/v1/jobs/{missing}{path}"), 404)
        assert missing in body["detail"]
    _problem(client.get("/api/v1/no-such-route"), 404)


def test_cancel_then_409(client):
    job = client.post("/api/v1/jobs", json=SEED_TASK).json()
    r = client.post(f"/api/v1/jobs/{job['id']}/cancel")
    assert r.status_code == 200 and r.json()["status"] == "cancelled" and r.json()["finished_at"]
    body = _problem(client.post(f"/api/v1/jobs/{job['id']}/cancel"), 409)
    assert "cancelled" in body["detail"]
    body = _problem(client.get(f"/api/v1/jobs/{job['id']}/result"), 404)
    assert "no result" in body["detail"]


def test_result_is_404_until_it_exists(client):
    job = client.post("/api/v1/jobs", json=SEED_TASK).json()
    body = _problem(client.get(f"/api/v1/jobs/{job['id']}/result"), 404)
    assert "queued" in body["detail"]


def test_idempotency_key(client):
    h = {"Idempotency-Key": "lift-42"}
    first = client.post("/api/v1/jobs", json=SEED_TASK, headers=h)
    again = client.post("/api/v1/jobs", json=SEED_TASK, headers=h)
    assert first.status_code == 202 and again.status_code == 200
    assert again.json()["id"] == first.json()["id"] and again.headers["location"] == first.headers["location"]
    body = _problem(client.post("/api/v1/jobs", json={**SEED_TASK, "duration": 2.0}, headers=h), 422)
    assert _fields(body) == {"Idempotency-Key"}
    assert client.get("/api/v1/jobs").json()["count"] == 1


def test_empty_idempotency_key_is_refused_not_a_key(client):
    """An empty header is not a key: it is refused naming the header, and never deduplicates."""
    body = _problem(client.post("/api/v1/jobs", json=SEED_TASK, headers={"Idempotency-Key": ""}), 422)
    assert _fields(body) == {"Idempotency-Key"}
    body = _problem(client.post("/api/v1/jobs", json={**SEED_TASK, "name": "other"}, headers={"Idempotency-Key": ""}), 422)
    assert _fields(body) == {"Idempotency-Key"}
    assert client.get("/api/v1/jobs").json()["count"] == 0
    assert client.post("/api/v1/jobs", json=SEED_TASK, headers={"Idempotency-Key": "k"}).status_code == 202


def test_keyset_pagination_and_status_filter(client):
    ids = [client.post("/api/v1/jobs", json={**SEED_TASK, "name": f"lift {i}"}).json()["id"] for i in range(5)]
    client.post(f"/api/v1/jobs/{ids[1]}/cancel")
    seen, cursor = [], None
    while True:
        page = client.get("/api/v1/jobs", params={"limit": 2, **({"cursor": cursor} if cursor else {})}).json()
        assert page["count"] == 5 and len(page["data"]) <= 2
        seen += [j["id"] for j in page["data"]]
        cursor = page["next_cursor"]
        if cursor is None:
            break
    assert seen == ids[::-1]  # newest first, each exactly once
    cancelled = client.get("/api/v1/jobs", params={"status": "cancelled"}).json()
    assert [j["id"] for j in cancelled["data"]] == [ids[1]] and cancelled["count"] == 1
    assert "cursor" in _fields(_problem(client.get("/api/v1/jobs", params={"cursor": "garbage"}), 422))
    assert "status" in _fields(_problem(client.get("/api/v1/jobs", params={"status": "done"}), 422))
    assert "limit" in _fields(_problem(client.get("/api/v1/jobs", params={"limit": 0}), 422))


def test_body_too_large_is_413(client_factory):
    client = client_factory(max_body_bytes=2048)
    big = {**SEED_TASK, "name": "x" * 3000}
    body = _problem(client.post("/api/v1/jobs", json=big), 413)
    assert body["limit"] == "max_body_bytes" and "2048" in body["detail"]

    def chunks():  # no Content-Length: counted as it streams
        yield b'{"name": "'
        for _ in range(10):
            yield b"y" * 500
        yield b'"}'

    body = _problem(client.post("/api/v1/jobs", content=chunks(), headers={"content-type": "application/json"}), 413)
    assert body["limit"] == "max_body_bytes"


def test_queued_cap_is_429_with_retry_after(client_factory):
    client = client_factory(max_queued_per_user=2, retry_after_s=7)
    for _ in range(2):
        assert client.post("/api/v1/jobs", json=SEED_TASK).status_code == 202
    r = client.post("/api/v1/jobs", json=SEED_TASK)
    body = _problem(r, 429)
    assert r.headers["retry-after"] == "7" and body["limit"] == "max_queued_per_user"
    first = client.get("/api/v1/jobs").json()["data"][0]["id"]
    client.post(f"/api/v1/jobs/{first}/cancel")  # room again
    assert client.post("/api/v1/jobs", json=SEED_TASK).status_code == 202


def test_health_and_example_task(client, client_factory):
    assert client.get("/api/v1/health").json() == {"status": "ok", "database": "ok"}
    assert client.get("/api/v1/example-task").json() == normalise_task(SEED_TASK)
    assert client.get("/api/v1/example-task?preset=seed").json() == normalise_task(SEED_PRESET_TASK)
    down = client_factory(database_url="postgresql+psycopg://nobody@127.0.0.1:1/none")
    body = _problem(down.get("/api/v1/health"), 503)
    assert "database unreachable" in body["detail"]


def test_body_that_is_not_text_is_422(client):
    r = client.post("/api/v1/jobs", content=b"\xff\xfe\x00garbage", headers={"content-type": "application/json"})
    assert _fields(_problem(r, 422)) == {"body"}


def test_get_on_a_post_only_api_route_is_405_behind_the_ui(client_factory, tmp_path):
    """With the UI served (its catch-all takes every GET), a POST-only API path answers 405 with
    Allow; an unknown API path stays a 404."""
    (tmp_path / "dist").mkdir()
    (tmp_path / "dist" / "index.html").write_text("<!doctype html><title>ui</title>")
    from fastapi.testclient import TestClient

    from liftsim.api.app import create_app

    plain = client_factory()
    settings = plain.app.state.settings.model_copy(update={"frontend_dist": str(tmp_path / "dist")})
    with TestClient(create_app(settings)) as ui_client:
        job = ui_client.post("/api/v1/jobs", json=SEED_TASK).json()
        r = ui_client.get(f"/api/v1/jobs/{job['id']}/cancel")
        _problem(r, 405)
        assert r.headers["allow"] == "POST"
        r = ui_client.get("/api/v1/sweeps/x/nothing-here")
        _problem(r, 404)
        assert ui_client.get("/some/ui/page").text.startswith("<!doctype html>")


def test_a_5000_digit_number_is_not_called_invalid_json(client):
    text = json.dumps(SEED_TASK).replace('"mass": 9.0', '"mass": ' + "9" * 5000)
    body = _problem(_post_raw(client, text), 422)
    assert _fields(body) == {"body"}
    message = body["errors"][0]["message"]
    assert "not valid JSON" not in message and "4300" in message, message
