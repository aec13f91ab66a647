"""transcription/native.py: a compiled Function computes what the interpreted one computes, a
library is compiled once and then loaded from the cache, and without a working compiler the
interpreted Functions are used. (The collocation stages themselves, compiled, are checked
against the NLP written out node by node in test_collocation_flat.py.)"""

import shutil
import subprocess

import casadi as ca
import numpy as np
import pytest

from liftsim.transcription import native

needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")


def _functions():
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y", 2)
    e = ca.vertcat(ca.sin(x[0]) * y[1] + ca.exp(x[1] / y[0]), ca.sqrt(x[2] ** 2 + 1e-6) - ca.log(y[1] ** 2 + 2))
    return {"value": ca.Function("t_value", [x, y], [e], {"cse": True}),
            "jac": ca.Function("t_jac", [x, y], [ca.jacobian(e, ca.vertcat(x, y))], {"cse": True})}


@needs_cc
def test_compiled_equals_interpreted(tmp_path, monkeypatch):
    monkeypatch.setattr(native, "CACHE_DIR", tmp_path)
    fns = _functions()
    out = native.compiled("t", fns)
    assert all(isinstance(out[k], ca.Function) and out[k] is not fns[k] for k in fns)
    assert len(list(tmp_path.glob("t_*.so"))) == 1
    rng = np.random.default_rng(3)
    for _ in range(5):
        x, y = rng.normal(size=3), rng.uniform(0.5, 2.0, size=2)
        for k in fns:
            a, b = out[k](x, y), fns[k](x, y)
            assert a.sparsity() == b.sparsity()
            np.testing.assert_allclose(a.full(), b.full(), rtol=1e-14, atol=0)


@needs_cc
def test_cached_library_is_loaded_without_compiling(tmp_path, monkeypatch):
    monkeypatch.setattr(native, "CACHE_DIR", tmp_path)
    native.compiled("t", _functions())

    def no_compiler(*args, **kwargs):
        raise AssertionError("compiled again")

    monkeypatch.setattr(subprocess, "run", no_compiler)
    out = native.compiled("t", _functions())
    np.testing.assert_allclose(out["value"]([0.1, 0.2, 0.3], [1.0, 1.5]).full(),
                               _functions()["value"]([0.1, 0.2, 0.3], [1.0, 1.5]).full(), rtol=1e-14)


def test_without_a_compiler_the_interpreted_functions(tmp_path, monkeypatch):
    monkeypatch.setattr(native, "CACHE_DIR", tmp_path)
    fns = _functions()
    monkeypatch.setenv("CC", "no-such-compiler-liftsim")
    assert native.compiled("t", fns) is fns
    monkeypatch.setenv("CC", "false")  # found, but fails
    if shutil.which("false") is not None:
        assert native.compiled("t", fns) is fns
    monkeypatch.delenv("CC")
    monkeypatch.setenv("LIFTSIM_COMPILE", "0")
    assert native.compiled("t", fns) is fns
    assert not list(tmp_path.glob("*.so"))


def _wait_for(path_glob, directory, timeout_s=120.0):
    import time

    t_end = time.monotonic() + timeout_s
    while time.monotonic() < t_end:
        found = list(directory.glob(path_glob))
        if found and not list(directory.glob("*.job")):
            return found
        time.sleep(0.2)
    return list(directory.glob(path_glob))


@needs_cc
def test_background_compile_returns_the_interpreted_functions_then_the_library(tmp_path, monkeypatch):
    monkeypatch.setattr(native, "CACHE_DIR", tmp_path)
    monkeypatch.setattr(native, "_SPAWNED", False)
    monkeypatch.delenv("LIFTSIM_COMPILE", raising=False)
    fns = _functions()
    assert native.compiled("t", fns, background=True) is fns  # nothing waits for the compiler
    assert len(list(tmp_path.glob("t_*.job"))) == 1
    libraries = _wait_for("t_*.so", tmp_path)
    assert len(libraries) == 1 and not list(tmp_path.glob("*.job")) and not list(tmp_path.glob("*.failed"))
    out = native.compiled("t", _functions(), background=True)  # the next process loads it
    assert all(out[k].class_name() == "External" for k in fns)
    np.testing.assert_allclose(out["jac"]([0.1, 0.2, 0.3], [1.0, 1.5]).full(),
                               fns["jac"]([0.1, 0.2, 0.3], [1.0, 1.5]).full(), rtol=1e-14)


@needs_cc
def test_wait_mode_compiles_in_the_calling_process(tmp_path, monkeypatch):
    monkeypatch.setattr(native, "CACHE_DIR", tmp_path)
    monkeypatch.setenv("LIFTSIM_COMPILE", "wait")
    out = native.compiled("t", _functions(), background=True)
    assert out["value"].class_name() == "External"
    assert len(list(tmp_path.glob("t_*.so"))) == 1 and not list(tmp_path.glob("*.job"))


def test_a_failed_background_compile_is_not_tried_again(tmp_path, monkeypatch):
    monkeypatch.setattr(native, "CACHE_DIR", tmp_path)
    monkeypatch.setattr(native, "_SPAWNED", False)
    monkeypatch.delenv("LIFTSIM_COMPILE", raising=False)
    broken = tmp_path / "broken-cc"
    broken.write_text("#!/bin/sh\nexit 1\n")
    broken.chmod(0o755)
    monkeypatch.setenv("CC", str(broken))
    fns = _functions()
    assert native.compiled("t", fns, background=True) is fns
    failed = _wait_for("t_*.failed", tmp_path)
    assert len(failed) == 1 and not list(tmp_path.glob("*.so"))
    monkeypatch.setattr(native, "_SPAWNED", False)
    assert native.compiled("t", fns, background=True) is fns
    assert not list(tmp_path.glob("*.job"))  # not queued again


_SOLVE_SEED = """
import json, sys
from liftsim.problem.task import SEED_TASK
from liftsim.solve import solve_task
from liftsim.transcription import local
r = solve_task(SEED_TASK)
kinds = sorted({f[k].class_name() for f in local._BUILT.values() for k in ("value", "jac", "hess")})
json.dump({"x": r["solver"]["x_opt"], "f": r["solver"]["objective"], "iterations": r["solver"]["iterations"],
           "tau": r["trajectory"]["joint_torques_Nm"], "kinds": kinds}, sys.stdout)
"""


@needs_cc
@pytest.mark.slow
def test_the_compiled_seed_solve_is_the_interpreted_one():
    """The paper transcription's per-call Functions and the result evaluation, compiled to C
    (LIFTSIM_COMPILE=wait: compiled now if the cache lacks them), against the same solve
    interpreted (LIFTSIM_COMPILE=0): the same iterations, design vector and torques."""
    import json
    import os
    import sys

    runs = {}
    for mode in ("wait", "0"):
        env = dict(os.environ, LIFTSIM_COMPILE=mode)
        out = subprocess.run([sys.executable, "-c", _SOLVE_SEED], env=env, capture_output=True, text=True,
                             check=True, timeout=600)
        runs[mode] = json.loads(out.stdout)
    assert runs["wait"]["kinds"] == ["External"] and runs["0"]["kinds"] == ["SXFunction"]
    assert runs["wait"]["iterations"] == runs["0"]["iterations"]
    np.testing.assert_allclose(runs["wait"]["x"], runs["0"]["x"], rtol=0, atol=1e-10)
    for j, tau in runs["0"]["tau"].items():
        np.testing.assert_allclose(runs["wait"]["tau"][j], tau, rtol=0, atol=1e-8)
