"""Measurements: listings that never read a recording, the migration that summarised the old
rows, per-user quotas, DELETE, content types, refusals of degenerate lifts naming their field,
and a bounded comparison of a 45,000-row recording."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from liftsim.db.engine import write_session

ROOT = Path(__file__).resolve().parents[2]
STOOP1 = ROOT / "bench" / "data" / "millard2017" / "stoop1.json"
KEYS = "alice:alice-secret-key,bob:bob-secret-key"
ALICE, BOB = {"X-API-Key": "alice-secret-key"}, {"X-API-Key": "bob-secret-key"}


def _stoop1() -> dict:
    return json.loads(STOOP1.read_text())


def test_listing_reads_the_stored_summaries_never_the_recordings(client, sqlite_url, monkeypatch):
    from sqlalchemy import event

    from liftsim.db.engine import get_engine
    from liftsim.measure.format import MeasuredLift

    for _ in range(3):
        assert client.post("/api/v1/measurements", content=STOOP1.read_bytes()).status_code == 201
    statements: list[str] = []
    engine = get_engine(sqlite_url)
    listener = lambda conn, cursor, sql, *a: statements.append(sql)  # noqa: E731
    event.listen(engine, "before_cursor_execute", listener)

    def no_decoding(*a, **k):
        raise AssertionError("a listing decoded a recording")

    monkeypatch.setattr(MeasuredLift, "model_validate", no_decoding)
    try:
        r = client.get("/api/v1/measurements")
        one = client.get(r.json()["data"][0]["links"]["self"])
    finally:
        event.remove(engine, "before_cursor_execute", listener)
    assert r.status_code == 200 and r.json()["count"] == 3 and one.status_code == 200
    row = r.json()["data"][0]
    assert row["n_samples"] == 181 and row["duration_s"] == pytest.approx(_stoop1()["t_s"][-1] - _stoop1()["t_s"][0])
    assert row["lift_phase"]["t_start_s"] == pytest.approx(2.14) and row["task"]["duration"] == pytest.approx(1.28)
    reads = [s for s in statements if "FROM measurements" in s]
    assert len(reads) == 3 and not any(re.search(r"measurements\.data\b", s) for s in reads), reads


@pytest.fixture(params=["sqlite", pytest.param("postgres", marks=pytest.mark.postgres)])
def empty_url(request, tmp_path):
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'liftsim.db'}"
    else:
        yield request.getfixturevalue("pg_url")


def test_migration_0003_summarises_the_rows_stored_before_it(empty_url):
    import sqlalchemy as sa

    from liftsim.db.engine import get_engine
    from liftsim.db.migrate import upgrade
    from liftsim.db.models import Measurement

    upgrade(empty_url, "0002")
    bad = {**_stoop1(), "t_s": _stoop1()["t_s"][:-1] + [1e308]}
    with get_engine(empty_url).begin() as conn:
        for row_id, data in (("good", _stoop1()), ("bad", bad)):
            conn.execute(sa.text("INSERT INTO measurements (id, owner, name, source_format, data, created_at) "
                                 "VALUES (:id, 'local', 'old', 'json', :data, '2026-12-01 00:00:00')"),
                         {"id": row_id, "data": json.dumps(data)})
    upgrade(empty_url)
    with write_session(empty_url) as s:
        good, old_bad = s.get(Measurement, "good"), s.get(Measurement, "bad")
        assert good.n_samples == 181 and good.summary["task"]["duration"] == pytest.approx(1.28)
        assert good.data_bytes == len(json.dumps(_stoop1(), separators=(",", ":"))) and good.source == _stoop1().get("source")
        assert old_bad.summary["task"] is None and "does not pass validation" in old_bad.summary["task_error"]


def test_quotas_name_their_limit_and_delete_frees_a_place(client_factory):
    c = client_factory(api_keys=KEYS, max_measurements_per_user=2)
    ids = [c.post("/api/v1/measurements", content=STOOP1.read_bytes(), headers=ALICE).json()["id"] for _ in range(2)]
    r = c.post("/api/v1/measurements", content=STOOP1.read_bytes(), headers=ALICE)
    assert r.status_code == 429 and r.json()["limit"] == "max_measurements_per_user" and "Retry-After" in r.headers
    assert c.post("/api/v1/measurements", content=STOOP1.read_bytes(), headers=BOB).status_code == 201  # per user
    assert c.delete(f"/api/v1/measurements/{ids[0]}", headers=BOB).status_code == 404  # not bob's
    d = c.delete(f"/api/v1/measurements/{ids[0]}", headers=ALICE)
    assert d.status_code == 204 and d.content == b""
    assert c.delete(f"/api/v1/measurements/{ids[0]}", headers=ALICE).status_code == 404
    assert c.get(f"/api/v1/measurements/{ids[0]}", headers=ALICE).status_code == 404
    assert c.get(f"/api/v1/measurements/{ids[0]}/data", headers=ALICE).status_code == 404
    assert c.post("/api/v1/measurements", content=STOOP1.read_bytes(), headers=ALICE).status_code == 201

    size = len(json.dumps(_stoop1(), separators=(",", ":")))
    c = client_factory(max_measurement_bytes_per_user=size + size // 2)
    assert c.post("/api/v1/measurements", content=STOOP1.read_bytes()).status_code == 201
    r = c.post("/api/v1/measurements", content=STOOP1.read_bytes())
    assert r.status_code == 413 and r.json()["limit"] == "max_measurement_bytes_per_user"
    assert c.get("/api/v1/measurements").json()["count"] == 1


def test_content_types_the_routes_do_not_read_are_415(client, seed_task):
    body = STOOP1.read_bytes()
    r = client.post("/api/v1/measurements", content=body, headers={"Content-Type": "application/xml"})
    assert r.status_code == 415 and r.headers["content-type"].startswith("application/problem+json")
    r = client.post("/api/v1/measurements", files={"file": ("stoop1.json", body, "application/json")})
    assert r.status_code == 415 and "multipart/form-data" in r.json()["detail"]
    r = client.post("/api/v1/jobs", content=json.dumps(seed_task), headers={"Content-Type": "text/plain"})
    assert r.status_code == 415
    r = client.post("/api/v1/jobs", content=json.dumps(seed_task), headers={"Content-Type": "application/x-www-form-urlencoded"})
    assert r.status_code == 415
    assert client.get("/api/v1/measurements").json()["count"] == 0 and client.get("/api/v1/jobs").json()["count"] == 0
    assert client.post("/api/v1/jobs", content=json.dumps(seed_task), headers={"Content-Type": "application/problem+json"}).status_code != 415
    # what the tests and the UI send still works (the UI uploads every format as application/octet-stream)
    for ctype in ("application/json", "application/octet-stream", "text/plain", None):
        headers = {"Content-Type": ctype} if ctype else {}
        assert client.post("/api/v1/measurements", content=body, headers=headers).status_code == 201, ctype
    assert client.post("/api/v1/jobs", json=seed_task).status_code == 202
    assert client.post("/api/v1/jobs", content=json.dumps(seed_task)).status_code == 415  # untyped: FastAPI would not read it


def _timescaled(k: float) -> dict:
    d = _stoop1()
    d["t_s"] = [k * t for t in d["t_s"]]
    return d


def _put_back() -> dict:
    """The recording, then the same motion backwards: the box ends where it started."""
    d = _stoop1()
    dt = d["t_s"][1] - d["t_s"][0]
    n = len(d["t_s"])
    d["t_s"] = d["t_s"] + [d["t_s"][-1] + dt * (i + 1) for i in range(n)]
    for key in ("box_com", "grf_N", "cop_x_m"):
        if key in d:
            d[key] = d[key] + d[key][::-1]
    d["points"] = {k: v + v[::-1] for k, v in d["points"].items()}
    d.pop("reference_series", None)
    return d


def _far_wrist() -> dict:
    d = _stoop1()
    d["points"]["wrist"] = [[x + 2.0, y] for x, y in d["points"]["wrist"]]
    return d


@pytest.mark.parametrize("data, field, words", [
    (_timescaled(4.9e-8 / 1.28), "lift_phase", "0.2 to 30 s"),
    (_timescaled(0.1), "lift_phase", "0.2 to 30 s"),
    (_timescaled(31.0), "lift_phase", "0.2 to 30 s"),
    (_timescaled(10.0), "duration", "less than or equal to 10"),
    (_put_back(), "end", "not carried anywhere"),
    (_far_wrist(), "start", "reach"),
], ids=["49ns", "0.13s", "40s", "12.8s-over-the-task-limit", "put-back", "out-of-reach"])
def test_degenerate_lifts_get_no_task_and_the_refusal_names_the_field(client, data, field, words):
    up = client.post("/api/v1/measurements", json=data)
    assert up.status_code == 201, up.text
    assert up.json()["task"] is None and words in up.json()["task_error"]
    r = client.post(up.json()["links"]["task"])
    assert r.status_code == 422, r.text
    errors = r.json()["errors"]
    assert errors[0]["field"].split(".")[0] == field and words in errors[0]["message"], errors


def test_compare_of_a_45000_row_recording_is_resampled_and_bounded(client, sqlite_url):
    from liftsim.db import queue
    from liftsim.db.measurements import summary_columns
    from liftsim.db.models import Measurement
    from liftsim.measure.format import MeasuredLift
    from liftsim.measure.summary import measurement_summary
    from liftsim.solve import solve_task

    d = _stoop1()
    t = np.asarray(d["t_s"])
    fine = np.linspace(t[0], t[-1], 45_000)

    def res(series):
        a = np.asarray(series, dtype=float)
        return (np.interp(fine, t, a) if a.ndim == 1 else np.stack([np.interp(fine, t, a[:, k]) for k in range(a.shape[1])], 1)).tolist()

    big = {**d, "t_s": fine.tolist(), "points": {k: res(v) for k, v in d["points"].items()},
           **{k: res(d[k]) for k in ("box_com", "grf_N", "cop_x_m") if k in d}}
    big.pop("reference_series", None)
    m = MeasuredLift.model_validate(big)
    summary = measurement_summary(m)
    with write_session(sqlite_url) as s:
        s.add(Measurement(id="big", owner="local", name="45k rows", source_format="json", data=big,
                          **summary_columns(big, summary)))
    job = client.post("/api/v1/jobs", json=summary["task"]).json()
    with write_session(sqlite_url) as s:
        c = queue.claim(s, "test-worker", 60)
        queue.complete(s, c.job_id, c.token, json.dumps(solve_task(c.task)), None)
    r = client.get(f"/api/v1/measurements/big/compare", params={"job_id": job["id"]})
    assert r.status_code == 200, r.text
    assert len(r.content) <= 300_000, len(r.content)
    low_back = r.json()["measured_analysis"]["low_back"]["moment_Nm"]
    assert len(low_back) <= 501
    assert r.json()["joint_angles"]["mean_rmse_deg"] < 30  # still the comparison of the same lift
