"""Sweep jobs are named by their grid point in workplace terms (sweep/naming.py)."""

from __future__ import annotations

import pytest

from liftsim.problem.task import SEED_TASK
from liftsim.problem.workplace import to_workplace
from liftsim.sweep.spec import expand


def test_nine_points_nine_names_in_kg_and_cm_above_the_floor():
    pts = expand({"base_task": SEED_TASK, "grid": {"box.mass": [5, 10, 15], "end.y": [1.0, 1.2, 1.37]}}, check_reach=False)
    names = [p.task["name"] for p in pts]
    assert len(set(names)) == 9
    for p in pts:
        V = to_workplace(p.task)["end"]["V_cm"]
        assert p.task["name"] == f"seed lift · box mass {p.point['box.mass']:.1f} kg, End V {V:.0f} cm"
        assert "end.y" not in p.task["name"] and "box.mass" not in p.task["name"]
