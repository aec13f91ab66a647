"""Schemathesis on the sweep and job routes, in process, with hostile numbers: no 5xx, and
every answer conforms to the API document.

The whole-API run (test_fuzz_api.py) rarely gets past a sweep's first check: a random grid key
is not a task field. Here POST /sweeps bodies keep schemathesis' base task and replace the grid
with numeric task paths over hostile values (±1e308, integers of 400 digits, bools, tiny and
negative numbers), so the grid's expansion, every point's validation and reach check, and the
queueing run; path parameters are often a real job or sweep of the user, so reads, cancels and
deletes meet real rows. Bounded (max_examples per operation) to well under a minute.
"""

from __future__ import annotations

import secrets
import shutil
import tempfile
from pathlib import Path

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from schemathesis.checks import positive_data_acceptance
from schemathesis.config._auth import OpenAPIAuthConfig
from schemathesis.generation.modes import GenerationMode

from liftsim.api.app import create_app
from liftsim.db.migrate import upgrade
from liftsim.problem.task import SEED_TASK
from liftsim.settings import Settings

pytestmark = pytest.mark.slow
KEY = "fuzz-sweeps-key-0123456789"
_DB_DIR = Path(tempfile.gettempdir()) / f"liftsim-fuzz-sweeps-{secrets.token_hex(6)}"
_DB_URL = f"sqlite:///{_DB_DIR / 'liftsim.db'}"
APP = create_app(Settings(_env_file=None, database_url=_DB_URL, api_keys=f"fuzzer:{KEY}", frontend_dist="/nonexistent",
                          max_queued_per_user=100_000), static=False)
ROUTES = r"^/api/v1/(sweeps|jobs)(/\{(sweep_id|job_id)\}(/cancel)?)?$"  # event streams: test_event_streams.py


def _schema(modes: list[GenerationMode]):
    # positive data only: the hooks below rewrite bodies and ids, which would turn schemathesis'
    # deliberately invalid cases valid (test_fuzz_api.py runs the negative ones on these routes)
    s = schemathesis.openapi.from_asgi("/api/v1/openapi.json", APP).include(path_regex=ROUTES)
    s.config.auth.openapi = OpenAPIAuthConfig(schemes={"APIKeyHeader": {"api_key": KEY}})
    s.config.generation.update(modes=modes)
    return s


hostile = _schema([GenerationMode.POSITIVE])

NUMERIC_PATHS = ["box.mass", "box.depth", "box.height", "start.x", "start.y", "end.x", "end.y", "duration",
                 "ergonomics.frequency_per_min", "ergonomics.asymmetry_deg", "transcription.n_nodes",
                 "subject.stature_m", "subject.mass_kg", "objective.weights.ankle_torque"]
NOT_FIELDS = ["box", "name", "box.weight", "subject", ""]
numbers = st.one_of(
    st.sampled_from([1e308, -1e308, 10**400, -(10**400), 10**30, 1e-308, 0, -1, 0.3, 1.2, 9.0, 200, 201]),
    st.floats(allow_nan=False, allow_infinity=False),
    st.integers(min_value=-(10**400), max_value=10**400),
    st.booleans(),
)
grids = st.dictionaries(st.sampled_from(NUMERIC_PATHS + NOT_FIELDS), st.lists(numbers, min_size=1, max_size=4),
                        min_size=1, max_size=2)
_REAL: dict[str, list[str]] = {"job_id": [], "sweep_id": []}  # filled once the database exists


@hostile.hook("flatmap_body")
def _hostile_grid(context, body):
    if context.operation is None or context.operation.path != "/api/v1/sweeps" or not isinstance(body, dict):
        return st.just(body)
    bases = st.sampled_from([body.get("base_task", SEED_TASK), SEED_TASK,
                             {**SEED_TASK, "transcription": {"kind": "collocation", "n_nodes": 20}}])
    return st.builds(lambda base, grid: {**body, "base_task": base, "grid": grid}, bases, grids)


@hostile.hook("flatmap_path_parameters")
def _real_ids(context, params):
    if not params:
        return st.just(params)
    choices = [st.just(params)]
    for name in ("job_id", "sweep_id"):
        if name in params and _REAL[name]:
            choices.append(st.sampled_from(_REAL[name]).map(lambda real, name=name: {**params, name: real}))
    return st.one_of(choices)


@pytest.fixture(scope="module", autouse=True)
def _database():
    from fastapi.testclient import TestClient

    _DB_DIR.mkdir()
    upgrade(_DB_URL)
    with TestClient(APP) as c:
        h = {"X-API-Key": KEY}
        _REAL["job_id"] += [c.post("/api/v1/jobs", json=SEED_TASK, headers=h).json()["id"] for _ in range(5)]
        for _ in range(3):
            r = c.post("/api/v1/sweeps", json={"base_task": SEED_TASK, "grid": {"box.mass": [5, 6]}}, headers=h).json()
            _REAL["sweep_id"].append(r["id"])
            _REAL["job_id"] += r["job_ids"]
    yield
    from liftsim.db.engine import dispose_engines

    dispose_engines()
    shutil.rmtree(_DB_DIR, ignore_errors=True)


FUZZ = settings(max_examples=25, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.function_scoped_fixture])


@hostile.parametrize()
@FUZZ
def test_hostile_grids_and_real_ids_never_get_a_5xx(case) -> None:
    # positive_data_acceptance is left out as in test_fuzz_api.py: a schema-valid task can be out
    # of reach, and a schema-valid grid can name a field that is not a number (a documented 422)
    response = case.call_and_validate(excluded_checks=[positive_data_acceptance])
    assert response.status_code < 500, response.text
    if case.method == "POST" and case.path == "/api/v1/sweeps" and response.status_code == 422:
        fields = [e["field"] for e in response.json()["errors"]]
        assert fields and all(f for f in fields), response.text  # a refusal names the field
