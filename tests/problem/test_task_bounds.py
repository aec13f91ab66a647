"""Degenerate tasks are refused by the task schema, naming the field, before they reach a solver.

Each bound and its reason is listed in docs/api.md ("Task bounds")."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from liftsim.problem.task import SEED_TASK, parse_task

SEED_SEGMENTS = {
    "shank": {"length": 0.44, "mass": 7.4, "com": 0.25, "inertia": 0.12},
    "thigh": {"length": 0.42, "mass": 16.0, "com": 0.18, "inertia": 0.26},
    "trunk": {"length": 0.52, "mass": 29.0, "com": 0.29, "inertia": 1.0},
    "upper_arm": {"length": 0.3, "mass": 4.0, "com": 0.13, "inertia": 0.03},
    "forearm": {"length": 0.4, "mass": 3.0, "com": 0.2, "inertia": 0.04},
    "head": {"length": 0.2, "mass": 5.0, "com": 0.1, "inertia": 0.03},
}


def _fields(task: dict) -> set[str]:
    from liftsim.api.errors import validation_errors

    with pytest.raises(ValidationError) as exc:
        parse_task(task)
    return {e["field"] for e in validation_errors(exc.value.errors(), task)}


@pytest.mark.parametrize("duration", [1e-300, 1e-9, 0.0, 0.29, 10.01, 1e308])
def test_duration_outside_the_range_humans_lift_in(duration):
    assert _fields({**SEED_TASK, "duration": duration}) == {"duration"}


@pytest.mark.parametrize("duration", [0.3, 1.2, 10.0])
def test_duration_inside_the_range_is_accepted(duration):
    assert parse_task({**SEED_TASK, "duration": duration}).duration == duration


@pytest.mark.parametrize("weight", [1e308, 1000.001, -1.0])
def test_objective_weights_are_bounded(weight):
    task = {**SEED_TASK, "objective": {"weights": {"ankle_torque": 1.0, "dynamic_effort": weight}}}
    assert _fields(task) == {"objective.weights.dynamic_effort"}


def test_objective_weight_at_the_bound_is_accepted():
    task = {**SEED_TASK, "objective": {"weights": {"ankle_torque": 1e3, "dynamic_effort": 0.0}}}
    assert parse_task(task).objective.weights["ankle_torque"] == 1e3


@pytest.mark.parametrize("feet, bad", [
    ({"heel_x": 0.2, "toe_x": -0.05}, {"subject.heel_x", "subject.toe_x"}),  # heel in front of toe
    ({"heel_x": 0.01}, {"subject.heel_x"}),  # heel ahead of the ankle
    ({"toe_x": -0.01}, {"subject.toe_x"}),  # toe behind the ankle
    ({"toe_x": 0.9}, {"subject.toe_x"}),  # a foot longer than any person's
])
def test_explicit_subject_heel_behind_the_ankle_and_toe_ahead(feet, bad):
    assert _fields({**SEED_TASK, "subject": {"segments": SEED_SEGMENTS, **feet}}) == bad


def test_explicit_subject_with_a_plausible_foot_is_accepted():
    task = parse_task({**SEED_TASK, "subject": {"segments": SEED_SEGMENTS, "heel_x": -0.05, "toe_x": 0.2}})
    assert (task.subject.heel_x, task.subject.toe_x) == (-0.05, 0.2)


SEGMENT_FIELDS = ("length", "mass", "com", "inertia")


@pytest.mark.parametrize("field", SEGMENT_FIELDS)
@pytest.mark.parametrize("value", [1e308, -1e308, 10**30, 1e-308, 0.0])
def test_explicit_segments_are_bounded_to_a_human_body(field, value):
    if field == "com" and value in (1e-308, 0.0):
        pytest.skip("a COM at the proximal joint is allowed")
    segments = {**SEED_SEGMENTS, "trunk": {**SEED_SEGMENTS["trunk"], field: value}}
    assert _fields({**SEED_TASK, "subject": {"segments": segments}}) == {f"subject.segments.trunk.{field}"}


def test_every_published_body_fits_the_segment_bounds():
    """The bounds hold every segment of the seed's Table 3 and of both scaled tables at the ends
    of the allowed stature and mass ranges, given as an explicit subject."""
    import itertools

    from liftsim.model.subjects import body_for_subject

    bodies = [body_for_subject("seed")] + [
        body_for_subject({"stature_m": h, "mass_kg": m, "table": t})
        for h, m, t in itertools.product((1.2, 2.2), (30.0, 160.0), ("de_leva_1996", "winter_2009"))]
    for body in bodies:
        segments = {s.name: {f: getattr(s, f) for f in SEGMENT_FIELDS} for s in body.segments}
        parse_task({**SEED_TASK, "subject": {"segments": segments}})
