"""Sweep grid expansion, validation (errors name the field), size cap, serpentine order, and
the local runner (one solver build for the whole grid)."""

import json

import pytest

from liftsim.problem.task import SEED_TASK
from liftsim.sweep import SweepError, expand, serpentine
from liftsim.sweep.local import run_local

GRID = {"box.mass": [5, 10, 15], "end.y": [1.0, 1.2, 1.4]}


def test_expand_row_major_with_normalised_tasks():
    pts = expand({"base_task": SEED_TASK, "grid": GRID})
    assert len(pts) == 9
    assert [p.point for p in pts[:4]] == [{"box.mass": 5, "end.y": 1.0}, {"box.mass": 5, "end.y": 1.2},
                                          {"box.mass": 5, "end.y": 1.4}, {"box.mass": 10, "end.y": 1.0}]
    for p in pts:
        assert p.task["box"]["mass"] == p.point["box.mass"] and p.task["end"]["y"] == p.point["end.y"]
        assert p.task["ergonomics"]["coupling"] == "good"  # defaults filled in
        assert p.task["end"]["x"] == SEED_TASK["end"]["x"]


@pytest.mark.parametrize("grid, field, words", [
    ({"box.colour": [1, 2]}, "grid.box.colour", "not a field"),
    ({"subject": [1, 2]}, "grid.subject", "not a numeric"),
    ({"box.mass": []}, "grid.box.mass", "non-empty list"),
    ({"box.mass": [1, "heavy"]}, "grid.box.mass", "finite numbers"),
    ({"box.mass": [5, 5]}, "grid.box.mass", "repeat"),
    ({"box.mass": [5, 80]}, "grid.box.mass", "at point"),       # task limit: mass <= 60
    ({"duration": [1.0, -1.0]}, "grid.duration", "at point"),
])
def test_invalid_grids_name_the_field(grid, field, words):
    with pytest.raises(SweepError) as exc:
        expand({"base_task": SEED_TASK, "grid": grid})
    assert any(e["field"] == field and words in e["message"] for e in exc.value.errors), exc.value.errors


@pytest.mark.parametrize("base, grid, field", [
    ({**SEED_TASK, "transcription": {"kind": "collocation"}}, {"transcription.n_nodes": [5]}, "grid.transcription.n_nodes"),
    ({**SEED_TASK, "objective": {"weights": {"ankle_torque": 1.0, "dynamic_effort": 0.5}}},
     {"objective.weights.dynamic_effort": [-1.0]}, "grid.objective.weights.dynamic_effort"),
])
def test_bad_grid_values_inside_unions_name_the_grid_field(base, grid, field):
    """Every error names the grid path (no union tags, never base_task.* for a grid value)."""
    with pytest.raises(SweepError) as exc:
        expand({"base_task": base, "grid": grid})
    assert {e["field"] for e in exc.value.errors} == {field}, exc.value.errors


def test_invalid_base_task_names_its_field():
    with pytest.raises(SweepError) as exc:
        expand({"base_task": {**SEED_TASK, "box": {"depth": 0.3, "height": 0.3}}, "grid": GRID})
    assert any(e["field"] == "base_task.box.mass" for e in exc.value.errors)


def test_unreachable_point_names_the_grid_field():
    with pytest.raises(SweepError) as exc:
        expand({"base_task": SEED_TASK, "grid": {"end.y": [1.2, 2.9]}})
    assert any(e["field"] == "grid.end.y" and "reach" in e["message"] for e in exc.value.errors), exc.value.errors


def test_grid_size_cap_names_the_limit():
    with pytest.raises(SweepError) as exc:
        expand({"base_task": SEED_TASK, "grid": {"box.mass": list(range(1, 21)), "duration": [1.0 + i / 10 for i in range(11)]}},
               max_points=200)
    assert exc.value.limit == "max_sweep_points" and "220 points" in exc.value.errors[0]["message"]


def test_integer_fields_take_whole_numbers():
    base = {**SEED_TASK, "transcription": {"kind": "collocation", "n_nodes": 20}}
    pts = expand({"base_task": base, "grid": {"transcription.n_nodes": [20.0, 30]}}, check_reach=False)
    assert [p.task["transcription"]["n_nodes"] for p in pts] == [20, 30]
    with pytest.raises(SweepError, match="whole numbers"):
        expand({"base_task": base, "grid": {"transcription.n_nodes": [20.5]}})


def test_serpentine_visits_neighbours_in_turn():
    pts = expand({"base_task": SEED_TASK, "grid": {"box.mass": [5, 10, 15], "end.y": [1.0, 1.2, 1.4],
                                                    "duration": [1.0, 1.2]}}, check_reach=False)
    order = serpentine(pts)
    assert sorted(p.index for p in order) == list(range(len(pts)))
    for a, b in zip(order, order[1:]):
        assert sum(abs(x - y) for x, y in zip(a.grid_index, b.grid_index)) == 1


def test_run_local_with_a_counting_solver():
    from analysis.synthetic import make_result, squat_lift

    calls, guesses = [], []

    def fake_solve(task, initial_guess=None):
        calls.append(task)
        guesses.append(initial_guess is not None)
        r = make_result(squat_lift, box_mass=task["box"]["mass"])
        r["solver"]["solver_reused"] = len(calls) > 1
        return r

    out = run_local({"base_task": SEED_TASK, "grid": GRID}, solve=fake_solve)
    assert len(calls) == 9 and out["n_builds"] == 1
    assert [r["index"] for r in out["rows"]] == list(range(9))
    lis = {r["point"]["box.mass"]: r["LI"] for r in out["rows"]}
    assert lis[5] < lis[10] < lis[15]
    assert out["warm_start"] == "initial_guess" and guesses == [False] + [True] * 8  # each neighbour offered
    cold = run_local({"base_task": SEED_TASK, "grid": GRID}, solve=fake_solve, warm_start=False)
    assert cold["warm_start"].startswith("off") and guesses[9:] == [False] * 9 and cold["n_warm_offered"] == 0


def test_run_local_real_solver_builds_once():
    """3×3 sweep with the real engine in one process: 9 solves, at most one build."""
    from liftsim.problem.structure import structure_key

    spec = {"base_task": SEED_TASK, "grid": {"box.mass": [5, 10, 15], "end.y": [1.0, 1.2, 1.4]}}
    out = run_local(spec)
    assert out["n_points"] == 9 and out["n_builds"] <= 1
    assert all(r["status"] == "succeeded" and r["success"] for r in out["rows"]), out["rows"]
    assert len({structure_key(p.task) for p in expand(spec)}) == 1
    by = {(r["point"]["box.mass"], r["point"]["end.y"]): r for r in out["rows"]}
    for y in (1.0, 1.2, 1.4):
        assert by[(5, y)]["LI"] < by[(10, y)]["LI"] < by[(15, y)]["LI"]
        # percent capable is a column of the table, and falls as the box gets heavier on this lift
        for g in ("women", "men"):
            assert by[(5, y)][f"capable_{g}_percent"] > by[(10, y)][f"capable_{g}_percent"] > by[(15, y)][f"capable_{g}_percent"]
    assert all(0 <= r["capable_women_percent"] <= r["capable_men_percent"] <= 100 for r in out["rows"])
    # warm start: every point after the first starts from its serpentine neighbour's x_opt
    assert out["warm_start"] == "initial_guess" and out["n_warm_offered"] == 8 and out["n_warm_started"] == 8
    assert by[(5, 1.0)]["warm_start"] == "ik" and sum(r["warm_start"] == "warm:x_opt" for r in out["rows"]) == 8
    it = out["iterations"]
    assert it["warm_started"]["n"] == 8 and it["cold"]["n"] == 1
    assert all(isinstance(r["iterations"], int) and r["iterations"] > 0 for r in out["rows"])


def test_run_local_retries_a_failed_warm_start_cold():
    from analysis.synthetic import make_result, squat_lift
    from liftsim.problem.errors import SolveFailed

    calls = []

    def solve_with_guess(task, initial_guess=None):
        calls.append(initial_guess is not None)
        r = make_result(squat_lift, box_mass=task["box"]["mass"])
        r["solver"]["iterations"] = 7 if initial_guess is not None else 30
        if initial_guess is not None and task["box"]["mass"] == 10:  # the warm start fails here
            r["solver"]["success"] = False
            raise SolveFailed("solver failed: Maximum_Iterations_Exceeded", r)
        return r

    out = run_local({"base_task": SEED_TASK, "grid": {"box.mass": [5, 10, 15]}}, solve=solve_with_guess)
    assert calls == [False, True, False, True]  # 10 kg: warm, then cold again
    assert out["n_warm_offered"] == 2 and out["n_cold_retries"] == 1 and out["n_warm_started"] == 1
    rows = {r["point"]["box.mass"]: r for r in out["rows"]}
    assert all(r["status"] == "succeeded" for r in rows.values())
    assert (rows[10]["cold_retry"], rows[10]["warm_start"], rows[10]["iterations"]) == (True, "cold", 30)
    assert (rows[15]["warm_start"], rows[15]["iterations"]) == ("warm", 7)
    assert out["iterations"]["cold"]["values"] == [30, 30] and out["iterations"]["warm_started"]["total"] == 7


def test_run_local_failed_point_is_a_row_not_a_crash():
    from analysis.synthetic import make_result, squat_lift
    from liftsim.problem.errors import SolveFailed

    def flaky_solve(task, initial_guess=None):
        r = make_result(squat_lift, box_mass=task["box"]["mass"])
        if task["box"]["mass"] == 10:
            r["solver"]["success"] = False
            raise SolveFailed("solver failed: Infeasible_Problem_Detected", r)
        return r

    out = run_local({"base_task": SEED_TASK, "grid": {"box.mass": [5, 10, 15]}}, solve=flaky_solve)
    status = {r["point"]["box.mass"]: (r["status"], r["success"]) for r in out["rows"]}
    assert status == {5: ("succeeded", True), 10: ("failed", False), 15: ("succeeded", True)}
    assert "Infeasible" in out["rows"][1]["error"]
    # the failed solve's last iterate has an LI and a compression, but the row shows none of them
    assert out["rows"][1]["LI"] is None and out["rows"][1]["peak_compression_N"] is None
    assert out["rows"][0]["LI"] is not None


def test_docs_sweep_example_is_valid():
    """docs/ergonomics.md's sweep spec expands to its 3x3 grid (examples that run)."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "ergonomics.md").read_text()
    spec = json.loads(re.search(r"```json\n(.*?)```", text, re.S).group(1))
    pts = expand(spec)
    assert len(pts) == 9 and pts[-1].point == {"box.mass": 15, "end.y": 1.4}


def test_spec_errors_are_formatted_as_the_apis():
    """The spec is a pydantic model whose errors name the input's paths (problem/validation.py):
    union tags of the task's `subject` are dropped, unknown fields and every bad axis are named."""
    spec = {"base_task": {**SEED_TASK, "subject": {"stature_m": 9.0, "mass_kg": 70}},
            "grid": {"box.mass": [1, "x"], "end.y": 3}, "colour": "red"}
    with pytest.raises(SweepError) as exc:
        expand(spec)
    fields = {e["field"]: e["message"] for e in exc.value.errors}
    assert set(fields) == {"base_task.subject.stature_m", "grid.box.mass", "grid.end.y", "colour"}, fields
    assert "2.2" in fields["base_task.subject.stature_m"] and "'x'" in fields["grid.box.mass"]
