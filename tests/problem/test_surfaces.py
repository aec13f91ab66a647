"""The workplace as an obstacle (problem/surfaces.py): which surfaces a task implies, shelves
that a box starts beneath, conflicts refused with their reason, and the NLP's clearance rows
against the exact ones."""

import casadi as ca
import numpy as np
import pytest

from liftsim.model.subjects import body_for_subject
from liftsim.problem import constraints as con
from liftsim.problem.errors import TaskUnreachable
from liftsim.problem.reach import check_reach
from liftsim.problem.resolved import resolve
from liftsim.problem.surfaces import SHELF_THICKNESS_M, UNDER_SHELF_GAP_M, task_surfaces
from liftsim.problem.task import SEED_TASK, parse_task

BENCH = {"box": {"depth": 0.30, "height": 0.30, "mass": 12.0}, "duration": 1.5,
         "subject": {"stature_m": 1.60, "mass_kg": 55.0}}


def _bench_task(start_y_floor=0.15, end_y_floor=1.0):
    ah = body_for_subject(BENCH["subject"]).ankle_height
    return parse_task({**BENCH, "start": {"x": 0.35, "y": start_y_floor - ah}, "end": {"x": 0.65, "y": end_y_floor - ah}})


def test_floor_box_to_bench_is_a_solid_block_beyond_the_floor_box():
    task = _bench_task()
    ah = body_for_subject(BENCH["subject"]).ankle_height
    s = task_surfaces(task, ah)
    assert s["start"].kind == "floor"
    end = s["end"]
    assert end.kind == "table" and not end.slab and end.bottom_y == pytest.approx(-ah)
    box_bottom_end = task.end.y + task.grip.y - 0.15
    assert end.top_y == pytest.approx(box_bottom_end)
    assert end.edge_x == pytest.approx(task.end.x + task.grip.x)  # under the box's centre
    start_far_face = task.start.x + task.grip.x + 0.15
    assert start_far_face <= end.edge_x  # the bench starts beyond the floor box


def test_seed_lift_box_starts_beneath_the_shelf():
    task = parse_task(SEED_TASK)
    ah = body_for_subject(task.subject).ankle_height
    s = task_surfaces(task, ah)
    assert s["start"].kind == "table" and s["end"].kind == "shelf"
    start_box_top = task.start.y + task.grip.y + task.box.height / 2
    assert s["end"].slab and s["end"].bottom_y == pytest.approx(start_box_top + UNDER_SHELF_GAP_M)
    assert s["end"].bottom_y < s["end"].top_y - SHELF_THICKNESS_M
    check_reach(task)  # it fits beneath: not refused


def test_a_box_that_cannot_fit_beneath_its_shelf_is_refused_with_the_reason():
    # start box top 2 cm above the shelf's underside, the shelf reaching over it
    task = parse_task({**SEED_TASK, "start": {"x": 0.49, "y": 0.98}, "end": {"x": 0.46, "y": 1.37}})
    with pytest.raises(TaskUnreachable) as e:
        check_reach(task)
    assert e.value.field == "start" and "beneath" in e.value.message


def test_smooth_clearances_match_the_exact_ones_away_from_contact():
    rt = resolve(SEED_TASK)
    rng = np.random.default_rng(2)
    q = ca.SX.sym("q", 5)
    P = ca.SX.sym("P", con.N_PARAMS)
    smooth = ca.Function("m", [q, P], [con.collision_margins(q, P)])
    for _ in range(20):
        qv = rng.uniform(rt.rom_lo, rt.rom_hi)
        exact = con.collision_margins_exact(qv, rt.P)
        sm = np.asarray(smooth(qv, rt.P)).ravel()
        nb = len(con.COLLISION_SEGMENTS)
        # body-box: never optimistic; surfaces: at most s·ln 3 optimistic
        assert np.all(sm[:nb] <= exact[:nb] + 1e-12)
        assert np.all(sm[nb:] <= exact[nb:] + con.COLLISION_SMOOTHING_M * np.log(3) + 1e-12)
        assert np.all(sm[nb:] >= exact[nb:] - 2 * con.ABS_SMOOTHING)
    assert len(exact) == con.N_CLEARANCES


def test_contact_allowance_is_a_function_of_time_not_of_the_node():
    nb = len(con.COLLISION_SEGMENTS)
    # the paper's 10 sequences: the resting contact at t = 0 and T only, as before
    lb = con.clearance_lower_bounds(10).reshape(10, con.N_CLEARANCES)
    assert np.all(lb[[0, -1], nb:] == -con.CONTACT_TOL_M) and np.all(lb[1:-1] == 0) and np.all(lb[:, :nb] == 0)
    # a fine grid's second node (t = T/27) gets two thirds of it, and the same time of a grid
    # twice as fine gets the same bound: the box may take the seed's first interval to rise clear
    fine, finer = (con.clearance_lower_bounds(n).reshape(n, con.N_CLEARANCES) for n in (28, 55))
    assert fine[1, nb:] == pytest.approx(-con.CONTACT_TOL_M * 2 / 3)
    np.testing.assert_allclose(fine[1], finer[2], atol=1e-15)
    np.testing.assert_allclose(fine[-2], fine[1], atol=1e-15)  # and so towards t = T
    assert np.all(fine[3:-3] == 0) and np.all(fine[:, :nb] == 0)
    np.testing.assert_allclose(con.clearance_lower_bounds_at([0.5 / 27]), finer[1:2], atol=1e-15)
