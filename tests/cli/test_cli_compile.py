"""`liftsim compile`: the engine's libraries are in the cache afterwards (compiled now, or
already there), and without a C compiler it says so and exits 1."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

LIFTSIM = str(Path(sys.executable).with_name("liftsim"))


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_compile_leaves_the_default_solvers_libraries_in_the_cache():
    out = subprocess.run([LIFTSIM, "compile"], capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr
    assert "every one of" in out.stdout and "paper/10/weighted/adaptive" in out.stdout
    # a process solving the default now loads every per-call Function compiled
    probe = ("from liftsim.solve import prepare; from liftsim.transcription import local; "
             "prepare('paper/10/weighted/adaptive'); "
             "print(sorted({f[k].class_name() for f in local._BUILT.values() for k in ('value', 'jac', 'hess')}))")
    kinds = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True, timeout=300)
    assert kinds.stdout.strip() == "['External']"


def test_without_a_compiler_it_says_so():
    env = dict(os.environ, CC="no-such-compiler-liftsim")
    out = subprocess.run([LIFTSIM, "compile"], capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 1
    assert "no C compiler" in out.stderr


def test_a_compiler_that_fails_is_reported_with_what_stays_interpreted(tmp_path):
    broken = tmp_path / "broken-cc"
    broken.write_text("#!/bin/sh\nexit 1\n")
    broken.chmod(0o755)
    env = dict(os.environ, CC=str(broken), LIFTSIM_COMPILED_DIR=str(tmp_path / "cache"))
    out = subprocess.run([LIFTSIM, "compile"], capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 1
    assert "could not be compiled" in out.stderr and not list((tmp_path / "cache").glob("*.so"))
