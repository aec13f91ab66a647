"""One settings object (liftsim/settings.py): nothing else in backend/ reads the environment (its
source, parsed), every setting has its environment name, default and one line of help, and
docs/settings.md lists them all as the class does."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

from liftsim import settings as settings_module
from liftsim.settings import EngineSettings, Settings, env_name, settings_table, with_table

ROOT = Path(__file__).resolve().parents[1]
BACKEND = ROOT / "backend"
SETTINGS_PY = BACKEND / "liftsim" / "settings.py"


def environment_reads(source: str) -> list[tuple[int, str]]:
    """(line, what) of every read of the process environment in `source`: os.environ used other
    than whole (dict(os.environ, ...) or os.environ.copy(), which hand the environment on to a
    child process), os.getenv, os.environb, and those names imported from os."""
    tree = ast.parse(source)
    whole: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            if isinstance(f, ast.Name) and f.id == "dict" and node.args:
                whole.add(id(node.args[0]))
            if isinstance(f, ast.Attribute) and f.attr == "copy" and not node.args:
                whole.add(id(f.value))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "os":
            if node.attr in ("getenv", "getenvb", "environb", "putenv", "unsetenv"):
                found.append((node.lineno, f"os.{node.attr}"))
            elif node.attr == "environ" and id(node) not in whole:
                found.append((node.lineno, "os.environ"))
        elif isinstance(node, ast.ImportFrom) and node.module == "os":
            found += [(node.lineno, f"from os import {a.name}") for a in node.names
                      if a.name in ("environ", "environb", "getenv", "getenvb")]
    return sorted(found)


def test_the_check_sees_each_kind_of_read():
    assert environment_reads("import os\nx = os.environ.get('A')\ny = os.environ['B']\nz = os.getenv('C')\n"
                             "w = 'D' in os.environ\nos.environ['E'] = '1'\nfrom os import getenv\n") == [
        (2, "os.environ"), (3, "os.environ"), (4, "os.getenv"), (5, "os.environ"), (6, "os.environ"),
        (7, "from os import getenv")]
    assert environment_reads("import os\nenv = dict(os.environ, A='1')\ne2 = os.environ.copy()\n") == []


def test_nothing_in_backend_reads_the_environment_but_the_settings():
    files = [p for p in BACKEND.rglob("*.py") if p != SETTINGS_PY and ".egg-info" not in str(p)]
    assert len(files) > 100
    reads = {str(p.relative_to(ROOT)): r for p in files if (r := environment_reads(p.read_text()))}
    assert reads == {}, f"read the environment through liftsim.settings instead: {reads}"


def test_every_setting_has_an_environment_name_a_default_and_one_line_of_help():
    names = [env_name(name, field) for name, field in Settings.model_fields.items()]
    assert len(set(names)) == len(names)
    for name, field in Settings.model_fields.items():
        assert field.description and "\n" not in field.description, name
        assert not field.is_required(), name
    assert set(EngineSettings.model_fields) <= set(Settings.model_fields)


@pytest.mark.parametrize("env, value, field, expected", [
    ("LIFTSIM_LOG_LEVEL", "warning", "log_level", "WARNING"),
    ("LIFTSIM_COMPILE", "wait", "compile", "wait"),
    ("LIFTSIM_COMPILED_DIR", "/tmp/liftsim-compiled-here", "compiled_dir", Path("/tmp/liftsim-compiled-here")),
    ("CC", "clang-99", "cc", "clang-99"),
    ("LIFTSIM_WORKER_NICE", "3", "worker_nice", 3),
])
def test_the_switches_once_read_directly_are_read_from_their_variables(monkeypatch, env, value, field, expected):
    monkeypatch.setenv(env, value)
    assert getattr(Settings(), field) == expected
    if field in EngineSettings.model_fields:
        assert getattr(EngineSettings(), field) == expected


@pytest.mark.parametrize("env, value", [("LIFTSIM_LOG_LEVEL", "LOUD"), ("LIFTSIM_COMPILE", "yes")])
def test_a_bad_value_is_refused_naming_the_setting(monkeypatch, env, value):
    monkeypatch.setenv(env, value)
    with pytest.raises(ValueError, match=env.removeprefix("LIFTSIM_").lower()):
        Settings()


def test_the_engine_settings_do_not_validate_the_service_ones(monkeypatch):
    monkeypatch.setenv("LIFTSIM_PORT", "not a port")
    with pytest.raises(ValueError):
        Settings()
    assert EngineSettings().compile in ("0", "1", "wait")


def test_docs_settings_lists_every_setting_as_the_class_does():
    doc = (ROOT / "docs" / "settings.md").read_text()
    assert settings_module.BEGIN in doc and settings_module.END in doc
    assert with_table(doc) == doc, "docs/settings.md is stale: python -m liftsim.settings --write docs/settings.md"
    table = settings_table()
    for name, field in Settings.model_fields.items():
        assert f"| `{env_name(name, field)}` |" in table


THREADS_CHILD = """
import os
import numpy  # its own OpenBLAS has started its threads: counted before, not by the difference
before = len(os.listdir("/proc/self/task"))
from liftsim.problem.task import SEED_TASK
from liftsim.solve import solve_task
solve_task(SEED_TASK)  # loads the Ipopt plugin, and CasADi's OpenBLAS with it
print(os.environ["OPENBLAS_NUM_THREADS"], len(os.listdir("/proc/self/task")) - before)
"""


def _threads_of_a_solve(given: str | None) -> tuple[str, int]:
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if given is not None:
        env["OPENBLAS_NUM_THREADS"] = given
    out = subprocess.run([sys.executable, "-c", THREADS_CHILD], env=env, capture_output=True, text=True, check=True)
    value, n_threads = out.stdout.split()
    return value, int(n_threads)


@pytest.mark.skipif(not Path("/proc/self/task").is_dir() or (os.cpu_count() or 1) < 2,
                    reason="counts threads in /proc (Linux); OpenBLAS starts no more threads than cores")
def test_the_engine_runs_the_blas_threads_it_is_given():
    """CasADi's OpenBLAS starts its threads (the calling one counts as one) when CasADi loads the
    Ipopt plugin; the engine hands it `blas_threads` first (settings.limit_blas_threads): one by
    default, OPENBLAS_NUM_THREADS when that is set. A solve adds no thread but those."""
    default, one, two = (_threads_of_a_solve(g) for g in (None, "1", "2"))
    assert (default, one, two) == (("1", 0), ("1", 0), ("2", 1))
