"""docker-compose.yml and Dockerfile: valid against the compose spec, and shaped as documented.

No Docker engine runs here, so the file is validated against the compose-spec JSON schema that
check-jsonschema vendors (offline), and its structure is asserted. The commands the services
run are checked to be real `liftsim` sub-commands; tests/deploy/test_compose_live.py runs them.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
COMPOSE = ROOT / "docker-compose.yml"
BIN = Path(sys.executable).parent
CHECK = [str(BIN / "check-jsonschema"), "--builtin-schema", "vendor.compose-spec"]
LIFTSIM_SERVICES = ("migrate", "api", "worker")


def _compose() -> dict:
    return yaml.safe_load(COMPOSE.read_text())


def _duration_s(text: str) -> float:
    """Compose duration ("6m", "1m30s", "90s") in seconds."""
    units = {"h": 3600, "m": 60, "s": 1, "ms": 1e-3, "us": 1e-6}
    parts = re.findall(r"(\d+(?:\.\d+)?)(ms|us|h|m|s)", text)
    assert parts and "".join(a + b for a, b in parts) == text, f"bad duration {text!r}"
    return sum(float(n) * units[u] for n, u in parts)


def test_compose_file_validates_against_vendored_spec() -> None:
    out = subprocess.run([*CHECK, str(COMPOSE)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr


def test_vendored_spec_rejects_a_broken_file(tmp_path: Path) -> None:
    """The check has teeth: an unknown key and a non-list `ports` are refused."""
    data = _compose()
    data["services"]["api"]["bogus_option"] = True
    data["services"]["worker"]["ports"] = 8000
    bad = tmp_path / "docker-compose.yml"
    bad.write_text(yaml.safe_dump(data))
    out = subprocess.run([*CHECK, str(bad)], capture_output=True, text=True, timeout=120)
    assert out.returncode != 0
    assert "bogus_option" in out.stdout + out.stderr


@pytest.mark.skipif(shutil.which("unshare") is None, reason="unshare(1) not available")
def test_validation_needs_no_network() -> None:
    """Run the same check in a network namespace with no interfaces up."""
    probe = subprocess.run(["unshare", "-n", "true"], capture_output=True)
    if probe.returncode != 0:
        pytest.skip("cannot create a network namespace here (needs root / user namespaces)")
    out = subprocess.run(["unshare", "-n", *CHECK, str(COMPOSE)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr


def test_services_shape() -> None:
    data = _compose()
    services = data["services"]
    assert set(services) == {"db", "migrate", "api", "worker"}

    db = services["db"]
    assert db["image"].startswith("postgres:16")
    assert "pg_isready" in " ".join(db["healthcheck"]["test"])
    volume = db["volumes"][0].split(":")[0]
    assert volume in data["volumes"], "the database lives on a named volume"

    migrate = services["migrate"]
    assert migrate["command"] == ["liftsim", "migrate"]
    assert migrate["depends_on"]["db"]["condition"] == "service_healthy"
    assert migrate.get("restart", "no") == "no", "one-shot"

    for name in ("api", "worker"):
        svc = services[name]
        assert svc["depends_on"]["db"]["condition"] == "service_healthy"
        assert svc["depends_on"]["migrate"]["condition"] == "service_completed_successfully"
        url = svc["environment"]["LIFTSIM_DATABASE_URL"]
        assert url.startswith("postgresql+psycopg://") and "@db:5432/" in url
        assert "LIFTSIM_API_KEYS" in svc["environment"]
        # one image, built once by the migrate service
        assert svc["image"] == migrate["image"]

    api = services["api"]
    assert api["command"] == ["liftsim", "serve", "--host", "0.0.0.0", "--port", "8000"]
    assert api["ports"] == ["127.0.0.1:8000:8000"]

    worker = services["worker"]
    assert worker["command"] == ["liftsim", "worker"]
    # `--scale worker=4` needs: no fixed container name and no published host port
    assert "container_name" not in worker and "ports" not in worker


def test_every_published_port_is_loopback() -> None:
    for name, svc in _compose()["services"].items():
        for port in svc.get("ports", []):
            assert str(port).startswith("127.0.0.1:"), f"{name} publishes {port} beyond loopback"


def test_worker_grace_period_covers_a_solve() -> None:
    """A normal `docker compose stop` must not SIGKILL a solve: the grace period is longer than
    the solver's wall-time limit the worker enforces (the setting's default)."""
    from liftsim.settings import Settings

    worker = _compose()["services"]["worker"]
    grace_s = _duration_s(worker["stop_grace_period"])
    limit_s = Settings(_env_file=None).solve_wall_time_s
    # the worker waits this long for its solve after SIGTERM before handing the job back
    finish_s = Settings(_env_file=None, shutdown_grace_s=worker["environment"]["LIFTSIM_SHUTDOWN_GRACE_S"]).shutdown_grace_s
    assert limit_s < finish_s < grace_s, (limit_s, finish_s, grace_s)


def _commands() -> dict[str, list[str]]:
    return {n: _compose()["services"][n]["command"] for n in LIFTSIM_SERVICES}


@pytest.mark.parametrize("service", LIFTSIM_SERVICES)
def test_service_command_is_a_liftsim_subcommand(service: str) -> None:
    argv = _commands()[service]
    assert argv[0] == "liftsim"
    sub, options = argv[1], [a for a in argv[2:] if a.startswith("--")]
    out = subprocess.run([str(BIN / "liftsim"), sub, "--help"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    for opt in options:
        assert opt in out.stdout, f"`liftsim {sub}` has no {opt} option"


def test_dockerfile_builds_frontend_and_backend() -> None:
    text = (ROOT / "Dockerfile").read_text()
    stages = re.findall(r"^FROM\s+(\S+)(?:\s+AS\s+(\S+))?", text, flags=re.M | re.I)
    assert len(stages) == 2
    (node_image, node_stage), (py_image, _) = stages
    assert node_image.startswith("node:") and node_stage
    assert py_image == "python:3.11-slim"
    assert "npm ci" in text and "npm run build" in text
    assert re.search(rf"COPY --from={node_stage} \S*frontend/dist ", text)
    assert re.search(r"pip install \S*backend", text)
    # a non-editable install cannot find the UI relative to the package: the image says where
    dest = re.search(rf"COPY --from={node_stage} \S+ (\S+)", text).group(1)
    assert re.search(rf"^ENV LIFTSIM_FRONTEND_DIST={re.escape(dest)}$", text, flags=re.M)
    # the engine's functions are compiled at build time, as the runtime user, where the image says
    compiled_dir = re.search(r"^ENV LIFTSIM_COMPILED_DIR=(\S+)$", text, flags=re.M).group(1)
    assert re.search(rf"chown liftsim .*{re.escape(compiled_dir)}", text)
    assert text.index("USER liftsim") < text.index("RUN liftsim compile") and "gcc" in text
    # every local path the Dockerfile copies exists in the repository
    for src in re.findall(r"^COPY (?!--from)(.+) \S+$", text, flags=re.M):
        for path in src.split():
            if (ROOT / path).exists():
                continue
            if path.startswith("frontend/") and not (ROOT / "frontend" / "package.json").exists():
                pytest.skip("frontend not scaffolded yet")
            raise AssertionError(f"Dockerfile copies missing {path}")
    ignored = (ROOT / ".dockerignore").read_text().split()
    for heavy in (".venv", "frontend/node_modules", "data", ".git"):
        assert heavy in ignored
