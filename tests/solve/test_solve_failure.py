"""A solve that fails says why: the status and the constraint groups still violated."""

import pytest

from liftsim.problem.errors import SolveFailed
from liftsim.problem.task import SEED_TASK
from liftsim.solve import solve_task


def test_infeasible_task_names_the_violated_constraint():
    # Within the chain's reach (so the reach check lets it through) but too far forward to
    # hold: the optimiser cannot place the wrist at the start target.
    task = dict(SEED_TASK, start={"x": 1.3, "y": 0.3})
    with pytest.raises(SolveFailed) as err:
        solve_task(task)
    msg = str(err.value)
    assert "Infeasible" in msg or "Iterations" in msg
    assert "still violated: wrist_start_m" in msg
    assert err.value.result["solver"]["success"] is False
    # a failed result carries its analysis too, computed from its own trajectory
    from liftsim.analysis import analyse

    failed = err.value.result
    assert failed["analysis"]["summary"] == analyse({k: v for k, v in failed.items() if k != "analysis"})["summary"]


def test_violations_are_ranked_in_their_units_not_as_numbers():
    """Half a metre off the wrist target ranks above 3.9 N·m of inverse-dynamics residual
    (two units of a couple of N·m), which ranks above a hundredth of a radian (0.57°)."""
    from liftsim.failure_reasons import worst_violations

    viol = {"inverse_dynamics_Nm": 3.9, "wrist_start_m": 0.519, "rom_rad": 0.01, "floor_m": 0.0}
    words = worst_violations({"solver": {"constraint_violations": viol}})
    assert words == "; still violated: wrist_start_m by 0.519, inverse_dynamics_Nm by 3.9, rom_rad by 0.01"


def _grid_outcome(n_nodes, answer_at=None):
    """A stand-in for solve_task on a collocation grid: fails (SolveFailed, 7 iterations) except
    on the grid of `answer_at` nodes, where it gives a result that keeps out of every surface."""

    def solve(grid, **kw):
        n = grid.transcription.n_nodes
        n_nodes.append((n, kw["ik_fallback"]))
        if n == answer_at:
            return {"solver": {"iterations": 5, "solve_time_s": 0.01, "initial_guess": "ik",
                               "min_surface_clearance_m": 0.0, "min_dense_clearance_m": 0.0}}
        raise SolveFailed("not found", {"solver": {"outcome": "not_found", "iterations": 7, "solve_time_s": 0.01}})

    return solve


def test_a_grid_that_answers_in_the_second_pass_lists_the_first_pass_grids(monkeypatch):
    """The collocation fallback's first pass (warm only, from the paper's nearest motion) and its
    second (after the continuation): the grids of both that were not taken are listed, each with
    the pass it was tried in (liftsim/continuation.py on_collocation_grid `tried`)."""
    from types import SimpleNamespace

    from liftsim import continuation, solve
    from liftsim.continuation import COLLOCATION_NODES
    from liftsim.problem.task import parse_task

    # the grid's warm start is sampled from the motion by its own solver: a stand-in that needs no build
    monkeypatch.setattr(solve, "get_solver", lambda key: (SimpleNamespace(guess_from=lambda rt, m: [0.0]), True))
    task = parse_task(SEED_TASK)
    calls, tried = [], []
    motion = lambda t: None  # noqa: E731 (never sampled by the stand-in)
    assert continuation.on_collocation_grid(task, _grid_outcome(calls), motion=motion, warm_only=True, tried=tried) is None
    assert calls == [(n, False) for n in COLLOCATION_NODES]
    last = COLLOCATION_NODES[-1]
    result = continuation.on_collocation_grid(task, _grid_outcome(calls, answer_at=last), tried=tried)
    listed = [(g["n_nodes"], g["warm_only"]) for g in result["solver"]["transcription_fallback"]["grids_tried"]]
    assert listed == [(n, True) for n in COLLOCATION_NODES] + [(n, False) for n in COLLOCATION_NODES[:-1]]
    assert all(g["iterations"] == 7 for g in result["solver"]["transcription_fallback"]["grids_tried"])
    from liftsim.cli.solve import _fallback_line  # `liftsim solve` names each grid and its pass

    line = _fallback_line(result["solver"])[0]
    assert line.count("from the nearest motion") == len(COLLOCATION_NODES), line
    assert line.count("-node grid") == len(listed), line


@pytest.mark.slow
def test_a_failed_solve_lists_the_grids_it_tried(monkeypatch):
    """When no grid gives a motion either, the failed result carries what the grids spent
    (`solver.grids_tried`). The floor-to-bench lift at 16 kg placed 70 cm out in 1.2 s: none of
    the paper transcription's guesses converges, and the grids here are stand-ins that fail."""
    import copy
    import sys
    from pathlib import Path

    from liftsim import continuation

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from test_human_posture import FLOOR_TO_BENCH

    real = continuation.on_collocation_grid

    def no_grid(task, solve_task, progress=None, motion=None, warm_only=False, tried=None):
        calls = []
        return real(task, _grid_outcome(calls), progress, None, warm_only=False, tried=tried)

    monkeypatch.setattr(continuation, "on_collocation_grid", no_grid)
    task = copy.deepcopy(FLOOR_TO_BENCH)
    task["box"]["mass"], task["end"]["x"], task["duration"] = 16.0, 0.70, 1.2
    with pytest.raises(SolveFailed) as err:
        solve_task(task)
    s = err.value.result["solver"]
    assert s["outcome"] == "not_found" and "transcription_fallback" not in s
    from liftsim.continuation import COLLOCATION_NODES

    assert [g["n_nodes"] for g in s["grids_tried"]] == list(COLLOCATION_NODES) * 2, s["grids_tried"]
