"""The flat collocation build (stages mapped over the grid, transcription/mapped.py) is the same
NLP as the same rows written out node by node (`flat=False`): same layout, same constraint
values and derivatives at any point, and the same solutions on six structures."""

import copy

import numpy as np
import pytest

from liftsim import solve
from liftsim.problem.resolved import resolve
from liftsim.problem.structure import structure_key
from liftsim.problem.task import SEED_TASK
from liftsim.transcription.collocation import Collocation


def _task(n_nodes, **over):
    return {**copy.deepcopy(SEED_TASK), "transcription": {"kind": "collocation", "n_nodes": n_nodes}, **over}


STRUCTURES = {
    "seed, 12 nodes": _task(12),
    "default preset, 16 nodes": {"preset": "default", "transcription": {"kind": "collocation", "n_nodes": 16},
                                 **{k: SEED_TASK[k] for k in ("start", "end", "box", "duration")}},
    "dynamic effort, 20 nodes": _task(20, objective="dynamic_effort"),
    "tma_constraint, 14 nodes": _task(14, objective="tma_constraint"),
    "weights with posture, squat, 12 nodes": _task(12, technique="squat", objective={"weights": {
        "ankle_torque": 1.0, "dynamic_effort": 0.5, "joint_acceleration": 1e-3, "neutral_posture": 0.05}}),
    "calibrated, 24 nodes": _task(24, objective="calibrated"),
}


def _both(task):
    n, tma = task["transcription"]["n_nodes"], task.get("objective") == "tma_constraint"
    return Collocation(n_nodes=n, tma_constraint=tma), Collocation(n_nodes=n, tma_constraint=tma, flat=False)


@pytest.mark.parametrize("tma", [False, True])
def test_same_layout_values_and_derivatives(tma):
    task = _task(11, objective="tma_constraint" if tma else "ankle_torque")
    flat, unrolled = _both(task)
    assert (flat.nx, flat.ng) == (unrolled.nx, unrolled.ng)
    assert flat.g_blocks == unrolled.g_blocks  # the row layout refine.py and result.py read
    rt = resolve(task)
    for a, b in zip(flat.bounds(rt), unrolled.bounds(rt)):
        np.testing.assert_array_equal(a, b)
    rng = np.random.default_rng(1)
    x0 = next(iter(flat.initial_guess(rt)))
    for x in (x0, x0 + 0.05 * rng.normal(size=x0.size)):
        lam_g = rng.normal(size=flat.ng)
        for name, args in (("nlp_f", (x, rt.P)), ("nlp_g", (x, rt.P)), ("nlp_grad_f", (x, rt.P)),
                           ("nlp_jac_g", (x, rt.P)), ("nlp_hess_l", (x, rt.P, 0.7, lam_g))):
            fa, fb = flat.solver.get_function(name), unrolled.solver.get_function(name)
            for va, vb in zip(fa.call(list(args)), fb.call(list(args))):
                va, vb = np.asarray(va.full()), np.asarray(vb.full())
                if name == "nlp_hess_l":  # Ipopt reads the upper triangle; compare the symmetric matrices
                    va, vb = np.triu(va) + np.triu(va, 1).T, np.triu(vb) + np.triu(vb, 1).T
                np.testing.assert_allclose(va, vb, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(vb).max()), err_msg=name)


@pytest.mark.slow
@pytest.mark.parametrize("label", list(STRUCTURES))
def test_same_solution(label, monkeypatch):
    task = STRUCTURES[label]
    key = structure_key(task)
    flat, unrolled = _both(task)
    monkeypatch.setitem(solve._CACHE, key, flat)
    a = solve.solve_task(task)
    monkeypatch.setitem(solve._CACHE, key, unrolled)
    b = solve.solve_task(task)
    assert a["solver"]["success"] and b["solver"]["success"], label
    assert a["solver"]["initial_guess"] == b["solver"]["initial_guess"]
    assert a["solver"]["objective"] == pytest.approx(b["solver"]["objective"], rel=1e-7, abs=1e-10)
    q_a, tau_a = flat.node_states(np.asarray(a["solver"]["x_opt"]), None)
    q_b, tau_b = unrolled.node_states(np.asarray(b["solver"]["x_opt"]), None)
    np.testing.assert_allclose(q_a, q_b, atol=1e-5)  # rad
    np.testing.assert_allclose(tau_a, tau_b, atol=1e-3)  # N·m
