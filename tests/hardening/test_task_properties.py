"""Property tests on task validation (liftsim.problem.task): hypothesis draws tasks.

- any finite, in-range task parses, survives a JSON round trip, and `normalise_task` is
  idempotent (normalising a normalised task changes nothing; it re-parses to the same model);
- any non-finite, negative or out-of-range number in any numeric field is rejected, and the
  error names that field's path.
"""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from liftsim.problem.task import SEED_TASK, normalise_task, parse_task

PROPS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _f(lo: float, hi: float, *, lo_open: bool = False, hi_open: bool = False) -> st.SearchStrategy[float]:
    return st.floats(min_value=lo, max_value=hi, exclude_min=lo_open, exclude_max=hi_open,
                     allow_nan=False, allow_infinity=False)


segment = st.fixed_dictionaries({"length": _f(0.05, 1.0), "mass": _f(0.5, 100),
                                 "com": _f(0, 1.0), "inertia": _f(1e-3, 10)})
SEGMENTS = ("shank", "thigh", "trunk", "upper_arm", "forearm", "head")

subjects = st.one_of(
    st.just("seed"),
    st.fixed_dictionaries({"stature_m": _f(1.2, 2.2), "mass_kg": _f(30, 160)},
                          optional={"table": st.sampled_from(["de_leva_1996", "winter_2009"])}),
    st.fixed_dictionaries({"segments": st.fixed_dictionaries({s: segment for s in SEGMENTS})},
                          optional={"heel_x": st.none() | _f(-0.2, 0, hi_open=True),
                                    "toe_x": st.none() | _f(0, 0.4, lo_open=True)}),
)
objectives = st.one_of(
    st.sampled_from(["ankle_torque", "dynamic_effort", "tma_constraint"]),
    st.dictionaries(st.sampled_from(["ankle_torque", "dynamic_effort"]), _f(0, 1e3), min_size=1)
    .filter(lambda w: sum(w.values()) > 0).map(lambda w: {"weights": w}),
)
transcriptions = st.one_of(
    st.just({"kind": "paper"}),
    st.builds(lambda n: {"kind": "collocation", "n_nodes": n}, st.integers(10, 200)),
)
ergonomics = st.fixed_dictionaries({}, optional={
    "frequency_per_min": _f(0, 20), "work_duration_h": _f(0, 8, lo_open=True),
    "coupling": st.sampled_from(["good", "fair", "poor"]), "asymmetry_deg": _f(0, 180)})
point = st.fixed_dictionaries({"x": _f(-3, 3), "y": _f(-3, 3)})

tasks = st.fixed_dictionaries(
    {
        "box": st.fixed_dictionaries({"depth": _f(0, 1.5, lo_open=True), "height": _f(0, 1.5, lo_open=True),
                                      "mass": _f(0, 60)}),
        "start": point,
        "end": point,
        "duration": _f(0.3, 10),
    },
    # a valid name is any text without control characters (liftsim/text.py; C0, DEL, C1 refused)
    optional={"name": st.text(st.characters(blacklist_categories=("Cc", "Cs")), max_size=200), "subject": subjects, "objective": objectives,
              "transcription": transcriptions, "ergonomics": ergonomics},
)


@PROPS
@given(tasks)
def test_valid_task_parses_and_normalises_idempotently(task: dict[str, Any]) -> None:
    normalised = normalise_task(task)
    # defaults are filled in: every documented optional field is present
    assert {"name", "subject", "objective", "transcription", "ergonomics"} <= set(normalised)
    # JSON round trip is lossless (the stored task is JSON)
    assert json.loads(json.dumps(normalised)) == normalised
    # idempotent: the normalised task is a fixed point and re-parses to the same model
    assert normalise_task(normalised) == normalised
    assert parse_task(normalised) == parse_task(task)
    # every number the caller gave is kept exactly
    assert normalised["box"] == task["box"] and normalised["duration"] == task["duration"]
    assert normalised["start"] == task["start"] and normalised["end"] == task["end"]


# (path, lower bound or None, lower open, upper bound or None, upper open, base override)
# The base override puts the task in the variant that owns the field (e.g. a scaled subject).
_SCALED = {"subject": {"stature_m": 1.75, "mass_kg": 75.0}}
_EXPLICIT = {"subject": {"segments": {s: {"length": 0.4, "mass": 5.0, "com": 0.2, "inertia": 0.05}
                                      for s in SEGMENTS}}}
_COLLOC = {"transcription": {"kind": "collocation", "n_nodes": 60}}
_WEIGHTS = {"objective": {"weights": {"ankle_torque": 1.0, "dynamic_effort": 0.5}}}
NUMERIC_FIELDS: list[tuple[tuple[str, ...], float | None, bool, float | None, bool, dict]] = [
    (("box", "depth"), 0, True, 1.5, False, {}),
    (("box", "height"), 0, True, 1.5, False, {}),
    (("box", "mass"), 0, False, 60, False, {}),
    (("start", "x"), -3, False, 3, False, {}),
    (("start", "y"), -3, False, 3, False, {}),
    (("end", "x"), -3, False, 3, False, {}),
    (("end", "y"), -3, False, 3, False, {}),
    (("duration",), 0.3, False, 10, False, {}),
    (("ergonomics", "frequency_per_min"), 0, False, 20, False, {"ergonomics": {}}),
    (("ergonomics", "work_duration_h"), 0, True, 8, False, {"ergonomics": {}}),
    (("ergonomics", "asymmetry_deg"), 0, False, 180, False, {"ergonomics": {}}),
    (("subject", "stature_m"), 1.2, False, 2.2, False, _SCALED),
    (("subject", "mass_kg"), 30, False, 160, False, _SCALED),
    (("subject", "segments", "thigh", "length"), 0.05, False, 1.0, False, _EXPLICIT),
    (("subject", "segments", "trunk", "mass"), 0.5, False, 100, False, _EXPLICIT),
    (("subject", "segments", "forearm", "com"), 0, False, 1.0, False, _EXPLICIT),
    (("subject", "segments", "head", "inertia"), 1e-3, False, 10, False, _EXPLICIT),
    (("subject", "heel_x"), -0.2, False, 0, True, _EXPLICIT),
    (("subject", "toe_x"), 0, True, 0.4, False, _EXPLICIT),
    (("objective", "weights", "dynamic_effort"), 0, False, 1e3, False, _WEIGHTS),
    (("transcription", "n_nodes"), 10, False, 200, False, _COLLOC),
]


@st.composite
def bad_numbers(draw, lo, lo_open, hi, hi_open, integer: bool):
    """A value outside [lo, hi] (respecting open ends), or non-finite, or negative where lo >= 0."""
    choices = [st.sampled_from([math.nan, math.inf, -math.inf])]
    if lo is not None:
        below = _f(-1e9, lo, hi_open=not lo_open) if not integer else st.integers(-10**6, int(lo) - 1)
        choices.append(below)
    if hi is not None:
        above = _f(hi, 1e9, lo_open=not hi_open) if not integer else st.integers(int(hi) + 1, 10**6)
        choices.append(above)
    return draw(st.one_of(choices))


def _set(task: dict, path: tuple[str, ...], value: Any) -> None:
    node = task
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


def _field_in_loc(path: tuple[str, ...], loc: tuple) -> bool:
    """pydantic puts union-variant tags in loc (e.g. subject.ScaledSubject.stature_m): the field
    path must appear in order, with only such tags in between."""
    names = [str(p) for p in loc]
    it = iter(names)
    return all(any(n == p for n in it) for p in path) and names[0] == path[0] and names[-1] == path[-1]


@pytest.mark.parametrize("path,lo,lo_open,hi,hi_open,base", NUMERIC_FIELDS,
                         ids=[".".join(f[0]) for f in NUMERIC_FIELDS])
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_bad_number_rejected_naming_the_field(data, path, lo, lo_open, hi, hi_open, base) -> None:
    task = json.loads(json.dumps({**SEED_TASK, **base}))
    integer = path[-1] == "n_nodes"
    value = data.draw(bad_numbers(lo, lo_open, hi, hi_open, integer))
    _set(task, path, value)
    with pytest.raises(ValidationError) as info:
        parse_task(task)
    locs = [tuple(e["loc"]) for e in info.value.errors()]
    assert any(_field_in_loc(path, loc) for loc in locs), (path, value, locs)
    # the rendered message names the field too (what the API's 422 problem shows)
    assert path[-1] in str(info.value)


def test_zero_duration_and_unknown_objective_rejected() -> None:
    for patch, field in (({"duration": 0}, "duration"), ({"objective": "min_fatigue"}, "objective")):
        with pytest.raises(ValidationError) as info:
            parse_task({**SEED_TASK, **patch})
        assert any(e["loc"][0] == field for e in info.value.errors())


# ---------------------------------------------------------------- the same rules over HTTP


@pytest.fixture(scope="module")
def api_client(tmp_path_factory):
    from fastapi.testclient import TestClient

    from liftsim.api.app import create_app
    from liftsim.db.engine import dispose_engines
    from liftsim.db.migrate import upgrade
    from liftsim.settings import Settings

    url = f"sqlite:///{tmp_path_factory.mktemp('props') / 'liftsim.db'}"
    upgrade(url)
    with TestClient(create_app(Settings(_env_file=None, database_url=url, api_keys="",
                                        frontend_dist="/nonexistent"), static=False)) as client:
        yield client
    dispose_engines()


@pytest.mark.parametrize("path,lo,lo_open,hi,hi_open,base", NUMERIC_FIELDS,
                         ids=[".".join(f[0]) for f in NUMERIC_FIELDS])
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_api_422_names_the_dotted_field(api_client, data, path, lo, lo_open, hi, hi_open, base) -> None:
    """POST /jobs with the bad number (NaN/Infinity sent as the JSON extensions Python emits):
    422 problem+json whose errors name exactly that field, and nothing is queued."""
    task = json.loads(json.dumps({**SEED_TASK, **base}))
    value = data.draw(bad_numbers(lo, lo_open, hi, hi_open, path[-1] == "n_nodes"))
    _set(task, path, value)
    r = api_client.post("/api/v1/jobs", content=json.dumps(task), headers={"content-type": "application/json"})
    assert r.status_code == 422, (path, value, r.text)
    assert r.headers["content-type"].startswith("application/problem+json")
    fields = [e["field"] for e in r.json()["errors"]]
    assert ".".join(path) in fields, (path, value, fields)
    assert api_client.get("/api/v1/jobs").json()["data"] == []  # every submission here is bad
