"""Schemathesis against the app's own OpenAPI document, in process (ASGI transport).

Every operation is called with generated (valid and invalid) inputs; each response must not be a
5xx and must conform to the document: declared status code, content type, headers, body schema.
The budget is bounded (max_examples per operation) so the whole run stays around a minute.
"""

from __future__ import annotations

import secrets
import shutil
import tempfile
from pathlib import Path

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.checks import positive_data_acceptance
from schemathesis.config._auth import OpenAPIAuthConfig

from liftsim.api.app import create_app
from liftsim.db.migrate import upgrade
from liftsim.settings import Settings

pytestmark = pytest.mark.slow
KEY = "fuzz-key-0123456789"

# The app is built at import (schemathesis parametrizes from its document, which needs no
# database); its SQLite file is migrated only when the tests run, and removed afterwards.
_DB_DIR = Path(tempfile.gettempdir()) / f"liftsim-fuzz-{secrets.token_hex(6)}"  # created by the fixture
_DB_URL = f"sqlite:///{_DB_DIR / 'liftsim.db'}"
# Keys configured, as in a deployment: the security the document declares is enforced
# (schemathesis also checks that requests without the key are refused).
APP = create_app(Settings(_env_file=None, database_url=_DB_URL, api_keys=f"fuzzer:{KEY}",
                          frontend_dist="/nonexistent", max_queued_per_user=10_000), static=False)
schema = schemathesis.openapi.from_asgi("/api/v1/openapi.json", APP)
# The key goes in through the document's own security scheme, so cases that deliberately omit
# it (negative and ignored-auth checks) really are sent without it.
schema.config.auth.openapi = OpenAPIAuthConfig(schemes={"APIKeyHeader": {"api_key": KEY}})


@pytest.fixture(scope="module", autouse=True)
def _database():
    _DB_DIR.mkdir()
    upgrade(_DB_URL)
    yield
    from liftsim.db.engine import dispose_engines

    dispose_engines()
    shutil.rmtree(_DB_DIR, ignore_errors=True)


@schema.parametrize()
@settings(max_examples=30, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.function_scoped_fixture])
def test_api_conforms_to_its_schema(case) -> None:
    # positive_data_acceptance is left out: the API rightly refuses some schema-valid input with
    # a documented 422 (a target out of the body's reach, a cursor it never issued), which no
    # JSON schema can express. Every other built-in check runs (no 5xx, status code, content
    # type, headers and body conformance, negative data rejected, auth enforced).
    response = case.call_and_validate(excluded_checks=[positive_data_acceptance])
    assert response.status_code < 500, response.text
