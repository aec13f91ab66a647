"""Reach check before any solve: refuse wrist targets the arm chain cannot reach.

Conservative by construction (it never refuses a feasible task): a target is refused only if
it lies farther from the ankle than the fully stretched chain (shank + thigh + trunk + upper
arm + forearm), or if the box held there (at the task's grip) would sit below the floor
(y = −ankle_height). It also refuses a task whose box at one end would sit inside the other
end's surface (problem/surfaces.py: a box that cannot fit beneath the shelf it is lifted onto).
Observed postures (task `postures`) are checked after the targets (problem/postures.py).
"""

from __future__ import annotations

import math

from liftsim.model.body import BodyModel
from liftsim.problem.errors import TaskUnreachable
from liftsim.problem.surfaces import surface_conflict
from liftsim.problem.postures import check_postures
from liftsim.problem.task import Task, parse_task, task_body

CHAIN = ("shank", "thigh", "trunk", "upper_arm", "forearm")


def max_reach_m(body: BodyModel) -> float:
    return float(sum(body.segment(b).length for b in CHAIN))


def check_reach(task: Task | dict, body: BodyModel | None = None) -> None:
    """Raise TaskUnreachable(field, message) for an unreachable start or end target."""
    task = parse_task(task)
    body = body or task_body(task)
    reach = max_reach_m(body)
    floor_y = -body.ankle_height
    for field in ("start", "end"):
        pt = getattr(task, field)
        dist = math.hypot(pt.x, pt.y)
        if dist > reach:
            raise TaskUnreachable(
                field,
                f"{field} wrist target ({pt.x:.3f}, {pt.y:.3f}) m is {dist:.3f} m from the ankle, "
                f"beyond the arm chain's reach of {reach:.3f} m",
            )
        bottom = pt.y + task.grip.y - task.box.height / 2
        if bottom < floor_y - 1e-9:
            raise TaskUnreachable(
                field,
                f"{field} wrist target ({pt.x:.3f}, {pt.y:.3f}) m puts the box bottom at y = "
                f"{bottom:.3f} m, below the floor at y = {floor_y:.3f} m",
            )
    conflict = surface_conflict(task, body.ankle_height)
    if conflict is not None:
        raise TaskUnreachable(*conflict)
    check_postures(task, body)
