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
