"""Check slots carry the clearance rows of the surfaces that are obstacles in their task
(problem/clearance.py `obstacle_ends`); a surface that is not there holds the inactive region,
whose rows never bind. Checked against the slot solvers with every row: the same motion."""

from __future__ import annotations

import numpy as np
import pytest

from liftsim import solve
from liftsim.problem import constraints as con
from liftsim.problem.clearance import CLEARANCES, COLLISION_SEGMENTS, SURFACE_ENDS, clearance_rows, obstacle_ends
from liftsim.problem.resolved import resolve
from liftsim.problem.task import SEED_TASK

from test_human_posture import FLOOR_TO_BENCH

KEY = "paper/10/weighted/adaptive"


def test_rows_of_the_ends():
    assert clearance_rows() == tuple(range(len(CLEARANCES)))
    end_only = [CLEARANCES[i] for i in clearance_rows(("end",))]
    assert end_only[:len(COLLISION_SEGMENTS)] == list(COLLISION_SEGMENTS)
    assert end_only[len(COLLISION_SEGMENTS):] and all(n.endswith("the end surface") for n in end_only[len(COLLISION_SEGMENTS):])
    assert [CLEARANCES[i] for i in clearance_rows(())] == list(COLLISION_SEGMENTS)


def test_which_surfaces_are_obstacles():
    # the floor-to-bench lift starts on the floor (no obstacle) and ends on a bench; the seed
    # lift starts on a table and ends in the air; measured surfaces at both ends are both obstacles
    assert obstacle_ends(resolve(FLOOR_TO_BENCH).P) == ("end",)
    assert obstacle_ends(resolve(SEED_TASK).P) == ("start",)
    both = dict(FLOOR_TO_BENCH, start={"x": 0.40, "y": FLOOR_TO_BENCH["start"]["y"] + 0.60},
                surfaces={"start": {"kind": "bench", "top_m": 0.60, "edge_m": 0.30},
                          "end": {"kind": "bench", "top_m": 0.85, "edge_m": 0.50}})
    assert obstacle_ends(resolve(both).P) == SURFACE_ENDS


def test_the_slot_solver_keys_name_what_they_leave_out():
    assert solve._slots_key(KEY, 4) == "paper/10/weighted/slots/4"
    assert solve._slots_key(KEY, 4, ends=("end",)) == "paper/10/weighted/slots/4/no_start"
    assert solve._slots_key(KEY, 4, True, ()) == "paper/10/weighted/slots/4/retry/no_start/no_end"
    built, _ = solve.get_solver(solve._slots_key(KEY, 4, ends=("end",)))
    full, _ = solve.get_solver(solve._slots_key(KEY, 4))
    n_rows = len(con.CLEARANCES) - len(clearance_rows(("end",)))
    assert built.slot_clearance_rows == clearance_rows(("end",)) and full.slot_clearance_rows == clearance_rows()
    assert full.ng - built.ng == n_rows * 4  # at each slot; the time sequences keep every row
    assert built.g_blocks["collision"] == full.g_blocks["collision"]


def _solve_with(monkeypatch, ends_of):
    """The result, and the keys of the slot solvers its rounds used."""
    keys, get = [], solve.get_solver
    monkeypatch.setattr(solve, "obstacle_ends", ends_of)
    monkeypatch.setattr(solve, "get_solver", lambda key: (keys.append(key), get(key))[1])
    r = solve.solve_task(dict(FLOOR_TO_BENCH, box={**FLOOR_TO_BENCH["box"], "mass": 16.0}))
    return r, [k for k in keys if "/slots/" in k]


@pytest.mark.slow
def test_the_rows_left_out_change_nothing_of_the_motion(monkeypatch):
    """16 kg placed 65 cm out in 1.5 s: its rounds with every clearance row and with the end
    surface's only reach the same motion (the start surface is the floor's inactive region), in
    the same rounds."""
    fewer, fewer_keys = _solve_with(monkeypatch, obstacle_ends)
    every, every_keys = _solve_with(monkeypatch, lambda P: SURFACE_ENDS)
    assert fewer_keys and all(k.endswith("/no_start") for k in fewer_keys)
    assert every_keys and not any("/no_" in k for k in every_keys)
    rf, re_ = fewer["solver"]["refinement"], every["solver"]["refinement"]
    assert rf["rounds"] and rf["holds_everywhere"] and re_["holds_everywhere"]
    assert [r["check_times_s"] for r in rf["rounds"]] == [r["check_times_s"] for r in re_["rounds"]]
    assert fewer["solver"]["objective"] == pytest.approx(every["solver"]["objective"], rel=1e-6)
    for j, q in fewer["trajectory"]["joint_angles_deg"].items():
        assert np.max(np.abs(np.asarray(q) - np.asarray(every["trajectory"]["joint_angles_deg"][j]))) < 1e-3, j
