"""A sweep spec: a base task and a grid over numeric task fields (dotted paths).

    {"base_task": {...}, "grid": {"box.mass": [5, 10, 15], "end.y": [1.0, 1.2, 1.4]}}

`SweepSpec` is the spec's shape (a pydantic model; its errors are formatted as the API's, by
problem/validation.py); `expand(spec)` also checks that each grid path is a numeric field of the
base task and every point a valid, reachable task, and returns the points (row-major over the grid keys, last key
fastest) with their normalised tasks; errors name the field (`grid.box.mass`). The API turns
each point into one job; every point shares the base task's structure (only NLP parameters
change), so workers reuse one solver build for the whole sweep. `serpentine(points)` is the
visit order of the local runner (sweep/local.py).
"""

from __future__ import annotations

import copy
import itertools
import math
from dataclasses import dataclass, field
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, ValidationError
from pydantic_core import PydanticCustomError

from liftsim.problem.errors import TaskUnreachable
from liftsim.problem.reach import check_reach as _check_reach
from liftsim.problem.task import Task, parse_task
from liftsim.problem.validation import validation_errors
from liftsim.sweep.naming import point_name
from liftsim.text import Name

DEFAULT_MAX_POINTS = 200


class SweepError(ValueError):
    """Invalid sweep spec: `errors` is a list of {field, message}; `limit` names a hit limit."""

    def __init__(self, errors: list[dict[str, str]], limit: str | None = None):
        self.errors, self.limit = errors, limit
        super().__init__("; ".join(f"{e['field']}: {e['message']}" for e in errors))


@dataclass
class SweepPoint:
    index: int
    point: dict[str, float]
    task: dict[str, Any]
    grid_index: tuple[int, ...] = field(default_factory=tuple)


def _get(task: dict[str, Any], path: str) -> Any:
    node: Any = task
    for part in path.split("."):
        if not isinstance(node, dict) or part not in node:
            raise KeyError(part)
        node = node[part]
    return node


def _set(task: dict[str, Any], path: str, value: Any) -> None:
    parts = path.split(".")
    node = task
    for part in parts[:-1]:
        node = node[part]
    node[parts[-1]] = value


def _short(value: Any) -> str:
    """repr of a value for an error message, shortened when long (a 400-digit integer)."""
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:20]}... ({len(text)} characters)"


def _point_text(point: dict[str, Any]) -> str:
    return "{" + ", ".join(f"{p!r}: {_short(v)}" for p, v in point.items()) + "}"


def _finite_number(v: Any) -> bool:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:  # an integer beyond every float (JSON allows 10**400)
        return False


def _grid_values(values: Any) -> list[float]:
    """One grid axis: a non-empty list of distinct finite numbers."""
    if not isinstance(values, list) or not values:
        raise PydanticCustomError("sweep_values", "expected a non-empty list of numbers")
    bad = [v for v in values if not _finite_number(v)]
    if bad:
        raise PydanticCustomError("sweep_values", "values must be finite numbers, got {bad}", {"bad": _short(bad[0])})
    if len(set(values)) != len(values):
        raise PydanticCustomError("sweep_values", "values repeat")
    return list(values)


def _grid(grid: Any) -> Any:
    if not isinstance(grid, dict) or not grid:
        raise PydanticCustomError("sweep_grid", 'required: a non-empty object {"dotted.path": [numbers, ...]}')
    return grid


class SweepSpec(BaseModel):
    """{base_task, grid: {dotted.path: [numbers]}, name?}; the base task is a full `Task`."""

    model_config = ConfigDict(extra="forbid")

    base_task: Task
    grid: Annotated[dict[str, Annotated[Any, AfterValidator(_grid_values)]], BeforeValidator(_grid)]
    name: Name | None = None


def _check_paths(base: dict[str, Any], grid: dict[str, list[float]]) -> tuple[dict[str, list[float]], list[dict[str, str]]]:
    """Each grid path must name a numeric field of the normalised base task; integer fields take
    whole numbers. (the grid as the task's types, errors naming `grid.<path>`)."""
    errors: list[dict[str, str]] = []
    checked: dict[str, list[float]] = {}
    for path, values in grid.items():
        name = f"grid.{path}"
        try:
            current = _get(base, path)
        except KeyError:
            errors.append({"field": name, "message": f"{path!r} is not a field of the task"})
            continue
        if isinstance(current, bool) or not isinstance(current, (int, float)):
            errors.append({"field": name, "message": f"{path!r} is not a numeric task field"})
            continue
        if isinstance(current, int):
            if any(float(v) != int(v) for v in values):
                errors.append({"field": name, "message": "this field takes whole numbers"})
                continue
            values = [int(v) for v in values]
        checked[path] = list(values)
    return checked, errors


def validate_spec(spec: Any, max_points: int = DEFAULT_MAX_POINTS) -> tuple[dict[str, Any], dict[str, list[float]]]:
    """The normalised base task and the checked grid, or SweepError naming each bad field."""
    if not isinstance(spec, dict):
        raise SweepError([{"field": "body", "message": "a sweep spec is an object {base_task, grid}"}])
    try:
        parsed = SweepSpec.model_validate(spec)
    except ValidationError as exc:
        raise SweepError(validation_errors(exc.errors(), spec)) from None
    base = parsed.base_task.model_dump(mode="json")
    checked, errors = _check_paths(base, parsed.grid)
    if errors:
        raise SweepError(errors)
    n = math.prod(len(v) for v in checked.values())
    if n > max_points:
        raise SweepError([{"field": "grid", "message": f"{n} points exceed the limit of {max_points} (setting max_sweep_points)"}],
                         limit="max_sweep_points")
    return base, checked


def expand(spec: Any, max_points: int = DEFAULT_MAX_POINTS, check_reach: bool = True) -> list[SweepPoint]:
    """Every grid point as a validated, normalised task (row-major, last grid key fastest)."""
    base, grid = validate_spec(spec, max_points)
    paths = list(grid)
    errors: list[dict[str, str]] = []
    points = []
    reach = _unreachable if check_reach else None
    for i, idx in enumerate(itertools.product(*(range(len(grid[p])) for p in paths))):
        point = {p: grid[p][k] for p, k in zip(paths, idx)}
        task = copy.deepcopy(base)
        for p, v in point.items():
            _set(task, p, v)
        try:
            parsed = parse_task(task)
        except ValidationError as exc:
            for err in exc.errors():
                loc = _input_path(err.get("loc", ()), task)
                culprit = next((p for p in paths if loc == p or loc.startswith(p + ".") or p.startswith(loc + ".")), None)
                fld = f"grid.{culprit}" if culprit else f"base_task.{loc}"
                msg = f"at point {_point_text(point)}: {err.get('msg')}"
                if not any(e["field"] == fld and e["message"] == msg for e in errors):
                    errors.append({"field": fld, "message": msg})
            continue
        if reach is not None:
            problem = reach(parsed)
            if problem is not None:
                fld, msg = problem
                culprit = next((p for p in paths if p.split(".")[0] == fld), None)
                errors.append({"field": f"grid.{culprit}" if culprit else fld, "message": f"at point {_point_text(point)}: {msg}"})
                continue
        normalised = parsed.model_dump(mode="json")
        normalised["name"] = point_name(str(normalised.get("name") or "lift"), point, normalised)
        points.append(SweepPoint(index=i, point=point, task=normalised, grid_index=idx))
    if errors:
        raise SweepError(errors[:20])
    return points


def _input_path(loc: tuple, task: dict[str, Any]) -> str:
    """The dotted input path of a pydantic error location: union tags such as "collocation" or
    "literal['ankle_torque', ...]" name a schema branch, not a field of `task`, and are left out."""
    out, node = [], task
    for i, part in enumerate(loc):
        if isinstance(node, dict) and part in node:
            out.append(str(part))
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            out.append(str(part))
            node = node[part]
        elif i == len(loc) - 1 and isinstance(node, dict) and isinstance(part, str) and "[" not in part:
            out.append(part)  # a missing or forbidden key
    return ".".join(out)


def _unreachable(task: Any) -> tuple[str, str] | None:
    """(field, message) for a point whose target is out of the body's reach, else None."""
    try:
        _check_reach(task)
    except TaskUnreachable as exc:
        return exc.field, f"out of reach: {exc}"
    return None


def axes(spec: dict[str, Any]) -> list[dict[str, Any]]:
    return [{"path": p, "values": list(v)} for p, v in spec["grid"].items()]


def serpentine(points: list[SweepPoint]) -> list[SweepPoint]:
    """Visit order in which consecutive points differ in one grid index by one step
    (boustrophedon over the row-major grid), so each point has a solved neighbour before it."""
    if not points or len(points[0].grid_index) <= 1:
        return list(points)

    return sorted(points, key=lambda p: tuple(_snake(list(p.grid_index))))


def _snake(idx: list[int]) -> list[int]:
    out = []
    parity = 0
    for v in idx:
        out.append(v if parity % 2 == 0 else -v)
        parity += v
    return out
