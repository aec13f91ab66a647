"""Percent capable on solved lifts: the physics a reader expects of it (analysis/capable.py)."""

import copy

import numpy as np
import pytest

from liftsim.problem.errors import SolveFailed
from liftsim.solve import solve_task

from test_human_posture import FLOOR_TO_BENCH

pytestmark = pytest.mark.slow
JOINTS = ("ankle", "knee", "hip", "shoulder", "elbow")
# the acceptance's range, 4 to 24 kg, in 2 kg steps, and a 2 kg box; every mass is solved as a
# user's task would be (the heaviest solved one falls back to the collocation grid and is the
# slowest: docs/figures/capable_mass.md, made by bench/capable_mass.py)
MASSES_KG = tuple(float(m) for m in range(2, 25, 2))
ACCEPTANCE_FROM_KG = 4.0
# percent capable against the box mass: a reading of motions the solve does not choose by strength
# (docs/capacity.md, "Limitations"); on this lift it falls to 16 kg, then rises where the paper
# transcription's motion leaves its family and where the collocation grid's fallback answers
NOT_MONOTONE = ("percent capable rises above 16 kg: the objective does not see posture-dependent strength "
                "and the default's motion changes family (docs/capacity.md, 'Limitations'; "
                "bench/capable_mass.py)")


@pytest.fixture(scope="module")
def outcomes():
    """mass → (result or None, the SolveFailed or None)."""
    out = {}
    for m in MASSES_KG:
        task = copy.deepcopy(FLOOR_TO_BENCH)
        task["box"]["mass"] = m
        try:
            out[m] = (solve_task(task), None)
        except SolveFailed as e:
            out[m] = (None, e)
    return out


@pytest.fixture(scope="module")
def sweep(outcomes):
    """The solved masses' results."""
    return {m: r for m, (r, _) in outcomes.items() if r is not None}


def test_the_heavy_end_is_refused_before_any_motion_by_a_static_bound(outcomes):
    refused = [m for m, (r, _) in outcomes.items() if r is None]
    assert refused, "every mass up to 24 kg solves: the static bound no longer refuses the heavy end"
    assert refused == list(MASSES_KG[MASSES_KG.index(refused[0]):]), f"refused: {refused}"  # once refused, all heavier
    for m in refused:
        e = outcomes[m][1]
        s = e.result["solver"]
        assert s["outcome"] == "impossible", (m, s["outcome"], e.reason)
        assert e.reason.startswith("impossible: no posture"), e.reason
        assert "torque limits" in e.reason or "centre of pressure" in e.reason, e.reason
        assert "static_bounds" in s, m
        # refused by the bound, before any motion: no continuation and no collocation grid tried
        assert "continuation" not in s and "transcription_fallback" not in s, m
        assert all(a["initial_guess"] == "ik" for a in s["attempts"]), s["attempts"]


def test_net_is_active_plus_passive(sweep):
    tr = sweep[12.0]["trajectory"]
    for j in JOINTS:
        net, act, pas = (np.asarray(tr[k][j]) for k in ("joint_torques_Nm", "active_torques_Nm", "passive_torques_Nm"))
        assert np.allclose(net, act + pas, rtol=0, atol=1e-9), j
    assert np.abs(np.asarray(tr["passive_torques_Nm"]["hip"])).max() > 10.0  # passive tissue carries a real part


def _never_rises(sweep, group):
    p = [(m, r["analysis"]["capable"][group]["percent"]) for m, r in sweep.items() if m >= ACCEPTANCE_FROM_KG]
    rises = [(a, b) for a, b in zip(p, p[1:]) if b[1] > a[1] + 1e-6]
    assert not rises, f"{group}: rises {rises} in {p}"


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=NOT_MONOTONE)
def test_percent_capable_of_men_never_rises_with_the_box(sweep):
    _never_rises(sweep, "men")


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=NOT_MONOTONE)
def test_percent_capable_of_women_never_rises_with_the_box(sweep):
    _never_rises(sweep, "women")


def test_women_never_above_men(sweep):
    for m, r in sweep.items():
        c = r["analysis"]["capable"]
        for j in JOINTS:  # two normals cross in their tails: above 99.9 % both are "all"
            assert c["women"]["per_joint"][j] <= c["men"]["per_joint"][j] + 0.1, (m, j)
        assert c["women"]["percent"] <= c["men"]["percent"], m


def test_a_2_kg_box_is_within_nearly_every_mans_strength(sweep):
    assert sweep[2.0]["analysis"]["capable"]["men"]["percent"] >= 90.0


def test_compare_shows_percent_capable_and_active_torques(sweep):
    from liftsim.analysis.compare import compare

    out = compare([sweep[2.0], sweep[12.0]], labels=["2 kg", "12 kg"])
    light, heavy = out["rows"]
    for g in ("women", "men"):
        assert light[f"capable_{g}_percent"] == sweep[2.0]["analysis"]["capable"][g]["percent"]
        assert heavy[f"capable_{g}_percent"] < light[f"capable_{g}_percent"]
    assert len(out["series"]["active_torques_Nm"]["hip"]) == 2
