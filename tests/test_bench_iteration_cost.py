"""bench/bench_iteration_cost.py groups Ipopt calls by solver and fits a cost per constraint row:
checked on stand-in calls whose cost is a known line in the rows, so the fit must return it."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench"))

import bench_iteration_cost as bic  # noqa: E402


def _calls():
    # 2 µs per row per iteration and 0.5 ms at no rows, 10 iterations a call, a quarter in functions
    out = []
    for solver, ng in (("paper, node-only", 300), ("paper, 4 check slots", 420), ("paper, 16 check slots", 780)):
        for _ in range(3):
            ms = 0.5 + 0.002 * ng
            out.append({"solver": solver, "ng": ng, "nx": 75, "iterations": 10, "wall_s": 10 * ms / 1000,
                        "functions_s": 0.25 * 10 * ms / 1000})
    out.append({"solver": "collocation, 40 nodes", "ng": 1669, "nx": 1, "iterations": 0, "wall_s": 0.01, "functions_s": 0.0})
    return out


def test_rows_per_solver_and_row_cost():
    rows, line = bic.table(_calls())
    assert [r[0] for r in rows] == ["paper, node-only", "paper, 4 check slots", "paper, 16 check slots"]  # no-iteration call left out
    assert [r[2] for r in rows] == [3, 3, 3] and [r[3] for r in rows] == [30, 30, 30]
    assert rows[0][4] == f"{0.5 + 0.002 * 300:.2f}" and rows[0][5] == "25 %"
    assert line == pytest.approx((2.0, 0.5))
