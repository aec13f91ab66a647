"""The paper transcription's derivatives, assembled per call by the chain rule
(transcription/local.py), equal CasADi's own derivatives of the written-out NLP (what nlpsol
builds when it is given none), and the assembly refuses an NLP it would get wrong."""

import casadi as ca
import numpy as np
import pytest

from liftsim.problem.resolved import resolve
from liftsim.problem.task import SEED_TASK
from liftsim.transcription import local as local_module
from liftsim.transcription import paper
from liftsim.transcription.local import LocalCalls


def _ad(oracle: ca.Function) -> dict[str, ca.Function]:
    """nlpsol's default derivative functions of an NLP oracle (x, p) -> (f, g)."""
    return {"nlp_grad_f": oracle.factory("grad_f", ["x", "p"], ["f", "grad:f:x"]),
            "nlp_jac_g": oracle.factory("jac_g", ["x", "p"], ["g", "jac:g:x"]),
            "nlp_hess_l": oracle.factory("hess_l", ["x", "p", "lam:f", "lam:g"], ["triu:hess:gamma:x:x"],
                                         {"gamma": ["f", "g"]})}


@pytest.fixture
def interpreted(monkeypatch):
    """The per-call Functions as SX, not the compiled libraries (transcription/native.py), whose
    Functions CasADi differentiates only once: the written-out NLP's Hessian needs two. The
    compiled ones are checked against these in test_native.py."""
    monkeypatch.setenv("LIFTSIM_COMPILE", "0")
    monkeypatch.setattr(local_module, "_BUILT", {})


@pytest.mark.parametrize("kwargs", [{"tma_constraint": True}, {"dense_limits": True}, {"n_slots": 4}],
                         ids=["tma", "dense", "slots"])
def test_paper_derivatives_equal_those_of_the_written_out_nlp(kwargs, interpreted):
    built = paper.Paper(**kwargs)
    rt = resolve(SEED_TASK)
    P = built.full_params(rt.P, [0.12, 0.61])  # two slots in use (no slots: P itself)
    rng = np.random.default_rng(7)
    x0 = next(iter(built.initial_guess(rt)))
    ref = _ad(built.solver.oracle())
    for x in (x0, x0 + 0.05 * rng.normal(size=x0.size)):
        lam_g = rng.normal(size=built.ng)
        for name, args in (("nlp_grad_f", [x, P]), ("nlp_jac_g", [x, P]), ("nlp_hess_l", [x, P, 0.7, lam_g])):
            ours = built.solver.get_function(name)
            for a, b in zip(ours.call(args), ref[name].call(args)):
                a, b = np.asarray(a.full()), np.asarray(b.full())
                np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10 * max(1.0, np.abs(b).max()), err_msg=name)
    # and Ipopt sees the same nonzeros as CasADi's own Jacobian would give it
    assert built.solver.get_function("nlp_jac_g").sparsity_out(1) == ref["nlp_jac_g"].sparsity_out(1)


def _toy(g_of):
    """A 3-variable NLP with one call of F(u, v) = (u0·v, sin u1), u = (p x0 + x1, x2), v = x0 − 1
    (inputs affine in x, one coefficient a parameter); `g_of(Y, x)` gives g."""
    u, v = ca.SX.sym("u", 2), ca.SX.sym("v")
    F = ca.Function("F", [u, v], [ca.vertcat(u[0] * v, ca.sin(u[1]))], ["u", "v"], ["y"])
    x, p = ca.MX.sym("x", 3), ca.MX.sym("p")
    local = LocalCalls(x)
    Y = local(F, u=ca.vertcat(p * x[0] + x[1], x[2]), v=x[0] - 1)["y"]
    f, g = 3 * Y[1] + x[2], g_of(Y, x)
    return local, x, p, f, g


def test_chain_rule_on_a_small_nlp_matches_its_written_out_derivatives():
    local, x, p, f, g = _toy(lambda Y, x: ca.vertcat(Y[0] - 2 * Y[1], x[0] + x[1]))
    _, _, fns = local.nlp(f, g, p)
    # written out by hand: y0 = (p x0 + x1)(x0 − 1), y1 = sin x2
    y0, y1 = (p * x[0] + x[1]) * (x[0] - 1), ca.sin(x[2])
    f_ref, g_ref = 3 * y1 + x[2], ca.vertcat(y0 - 2 * y1, x[0] + x[1])
    lam_f, lam_g = ca.MX.sym("lf"), ca.MX.sym("lg", 2)
    ref = ca.Function("ref", [x, p, lam_f, lam_g],
                      [f_ref, g_ref, ca.gradient(f_ref, x), ca.jacobian(g_ref, x),
                       ca.triu(ca.hessian(lam_f * f_ref + ca.dot(lam_g, g_ref), x)[0])])
    for xv, pv, lf, lg in ((np.array([0.3, -1.2, 0.8]), 1.7, 0.9, np.array([0.4, -2.0])),
                           (np.array([-0.5, 0.1, 2.1]), -0.6, 1.3, np.array([-1.1, 0.7]))):
        r = [np.asarray(v.full()) for v in ref(xv, pv, lf, lg)]
        ours = [fns["grad_f"](xv, pv)[0], fns["jac_g"](xv, pv)[0], fns["grad_f"](xv, pv)[1],
                fns["jac_g"](xv, pv)[1], fns["hess_lag"](xv, pv, lf, lg)]
        for a, b in zip(ours, r):
            np.testing.assert_allclose(np.asarray(ca.DM(a).full()), b, rtol=1e-12, atol=1e-12)


def test_rows_nonlinear_in_the_outputs_or_inputs_nonlinear_in_x_are_refused():
    local, x, p, f, g = _toy(lambda Y, x: ca.vertcat(Y[0] * Y[1], x[0]))
    with pytest.raises(ValueError, match="affine"):
        local.nlp(f, g, p)
    local, x, p, f, g = _toy(lambda Y, x: ca.vertcat(Y[0], x[0] ** 2))
    with pytest.raises(ValueError, match="affine"):
        local.nlp(f, g, p)
    u = ca.SX.sym("u")
    F = ca.Function("F", [u], [ca.sin(u)], ["u"], ["y"])
    xs, ps = ca.MX.sym("x", 2), ca.MX.sym("p")
    local = LocalCalls(xs)
    y = local(F, u=xs[0] * xs[1])["y"]
    with pytest.raises(ValueError, match="linear in x"):
        local.nlp(y, xs[0] + ps, ps)
