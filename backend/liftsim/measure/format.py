"""A measured lift as data: the `liftsim.measured_lift/1` format (JSON, with a CSV variant).

The frame is the sagittal plane of the person: +x forward (towards the box), +y up, metres.
Any origin will do; `floor_y_m` says where the floor is (else the lowest heel/toe sample, or
the ankle centre less the stature-scaled ankle height). The kinematics are given in exactly one
of three ways, all per sample of `t_s`:
- `points`: joint centres ankle, knee, hip, shoulder, elbow, wrist (heel, toe optional), [x, y];
- `body_angle_deg`: absolute segment angles shank, thigh, trunk, upper_arm, forearm, CCW from +x
  (as a result's `trajectory.body_angle_deg`; upright standing is 90° for the legs and trunk
  and −90° for the hanging arms);
- `joint_angles_deg`: q = ankle, knee, hip, shoulder, elbow, anatomical and flexion-positive,
  0 = upright with the arms hanging (as a result's `trajectory.joint_angles_deg`).
Optional per-sample series: `box_com` [x, y]; `grf_N` [Fx, Fy], the floor's force on the feet;
`cop_x_m`, the centre of pressure; `reference_series`, named series kept as they are (for
example a lab's own L5/S1 moments).

CSV variant: leading `# key: value` lines carry the scalars (`name`, `source`, `floor_y_m`,
`subject.stature_m`, `subject.mass_kg`, `subject.sex`, `box.mass_kg`, `box.depth_m`,
`box.height_m`); then one header row and one row per sample. Columns: `t_s`; `<point>_x_m`,
`<point>_y_m`; `<segment>_angle_deg`; `<joint>_deg`; `box_com_x_m`, `box_com_y_m`;
`grf_x_N`, `grf_y_N`; `cop_x_m`; `ref:<name>` for reference series.

Every number is finite and within a physical range (docs/measurements.md, "Ranges"): times
within a day of the recording's origin, positions within 1 km of it, angles within ten turns,
forces within 100 kN. Names, sources and series names hold no control characters (NUL and the
like: PostgreSQL cannot store NUL in text, so both databases refuse them alike).
"""

from __future__ import annotations

import csv
import io
import json
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from liftsim.text import Name, no_control

FORMAT = "liftsim.measured_lift/1"
T_MAX_S = 86_400.0  # a day: any clock a lab's recording starts from
POS_MAX_M = 1_000.0  # any lab's origin lies within a kilometre of the person
ANGLE_MAX_DEG = 3_600.0  # ten turns, for unwrapped angles
FORCE_MAX_N = 100_000.0  # some 70 body weights, far above any lift's ground reaction
REFERENCE_MAX = 1e9  # a lab's own series, any unit
Finite = Annotated[float, Field(allow_inf_nan=False)]
Seconds = Annotated[float, Field(ge=-T_MAX_S, le=T_MAX_S, allow_inf_nan=False)]
Metres = Annotated[float, Field(ge=-POS_MAX_M, le=POS_MAX_M, allow_inf_nan=False)]
Degrees = Annotated[float, Field(ge=-ANGLE_MAX_DEG, le=ANGLE_MAX_DEG, allow_inf_nan=False)]
Newtons = Annotated[float, Field(ge=-FORCE_MAX_N, le=FORCE_MAX_N, allow_inf_nan=False)]
XY = Annotated[list[Metres], Field(min_length=2, max_length=2)]  # [x, y]
XY_N = Annotated[list[Newtons], Field(min_length=2, max_length=2)]  # [Fx, Fy]


JOINT_POINTS = ("ankle", "knee", "hip", "shoulder", "elbow", "wrist")
FOOT_POINTS = ("heel", "toe")
SEGMENTS = ("shank", "thigh", "trunk", "upper_arm", "forearm")
JOINTS = ("ankle", "knee", "hip", "shoulder", "elbow")
PointName = Literal["ankle", "knee", "hip", "shoulder", "elbow", "wrist", "heel", "toe"]
SegmentName = Literal["shank", "thigh", "trunk", "upper_arm", "forearm"]
JointName = Literal["ankle", "knee", "hip", "shoulder", "elbow"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class MeasuredSubject(_Strict):
    stature_m: Annotated[float, Field(ge=1.2, le=2.2, allow_inf_nan=False)] | None = None
    mass_kg: Annotated[float, Field(ge=30, le=160, allow_inf_nan=False)] | None = None
    sex: Literal["male", "female"] | None = None


class MeasuredBox(_Strict):
    mass_kg: Annotated[float, Field(ge=0, le=60, allow_inf_nan=False)]
    depth_m: Annotated[float, Field(gt=0, le=1.5, allow_inf_nan=False)] | None = None
    height_m: Annotated[float, Field(gt=0, le=1.5, allow_inf_nan=False)] | None = None


class MeasuredLift(_Strict):
    format: Literal["liftsim.measured_lift/1"] = FORMAT
    name: Name = "measured lift"
    source: Annotated[str, Field(max_length=2000), no_control("\t\n\r")] | None = None
    subject: MeasuredSubject = Field(default_factory=MeasuredSubject)
    box: MeasuredBox | None = None
    floor_y_m: Metres | None = None
    t_s: Annotated[list[Seconds], Field(min_length=3, max_length=100_000)]
    points: dict[PointName, list[XY]] | None = None
    body_angle_deg: dict[SegmentName, list[Degrees]] | None = None
    joint_angles_deg: dict[JointName, list[Degrees]] | None = None
    box_com: list[XY] | None = None
    grf_N: list[XY_N] | None = None
    cop_x_m: list[Metres] | None = None
    reference_series: dict[Annotated[str, Field(max_length=100), no_control()],
                           list[Annotated[float, Field(ge=-REFERENCE_MAX, le=REFERENCE_MAX, allow_inf_nan=False)]]] | None = None

    @model_validator(mode="after")
    def _consistent(self) -> "MeasuredLift":
        n = len(self.t_s)
        if any(b <= a for a, b in zip(self.t_s, self.t_s[1:])):
            raise ValueError("t_s must increase strictly")
        given = [k for k in ("points", "body_angle_deg", "joint_angles_deg") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of points, body_angle_deg, joint_angles_deg (got {given or 'none'})")
        need = {"points": JOINT_POINTS, "body_angle_deg": SEGMENTS, "joint_angles_deg": JOINTS}[given[0]]
        missing = [k for k in need if k not in getattr(self, given[0])]
        if missing:
            raise ValueError(f"{given[0]} misses {missing}")
        for field in ("points", "body_angle_deg", "joint_angles_deg", "reference_series"):
            for key, series in (getattr(self, field) or {}).items():
                if len(series) != n:
                    raise ValueError(f"{field}.{key} has {len(series)} samples, t_s has {n}")
        for field in ("box_com", "grf_N", "cop_x_m"):
            series = getattr(self, field)
            if series is not None and len(series) != n:
                raise ValueError(f"{field} has {len(series)} samples, t_s has {n}")
        return self


def parse_measured(data: dict | MeasuredLift) -> MeasuredLift:
    return data if isinstance(data, MeasuredLift) else MeasuredLift.model_validate(data)


def to_json(m: MeasuredLift) -> str:
    return m.model_dump_json(exclude_none=True)


def from_json(text: str | bytes) -> MeasuredLift:
    return MeasuredLift.model_validate(json.loads(text))


_SCALARS = ("name", "source", "floor_y_m", "subject.stature_m", "subject.mass_kg", "subject.sex",
            "box.mass_kg", "box.depth_m", "box.height_m")


def _columns(m: MeasuredLift) -> dict[str, list[float]]:
    cols: dict[str, list[float]] = {"t_s": list(m.t_s)}
    for k, v in (m.points or {}).items():
        cols[f"{k}_x_m"], cols[f"{k}_y_m"] = [p[0] for p in v], [p[1] for p in v]
    for k, v in (m.body_angle_deg or {}).items():
        cols[f"{k}_angle_deg"] = list(v)
    for k, v in (m.joint_angles_deg or {}).items():
        cols[f"{k}_deg"] = list(v)
    for name, (cx, cy) in (("box_com", ("box_com_x_m", "box_com_y_m")), ("grf_N", ("grf_x_N", "grf_y_N"))):
        if getattr(m, name) is not None:
            cols[cx], cols[cy] = [p[0] for p in getattr(m, name)], [p[1] for p in getattr(m, name)]
    if m.cop_x_m is not None:
        cols["cop_x_m"] = list(m.cop_x_m)
    for k, v in (m.reference_series or {}).items():
        cols[f"ref:{k}"] = list(v)
    return cols


def to_csv(m: MeasuredLift) -> str:
    out = io.StringIO()
    d = m.model_dump(exclude_none=True)
    out.write(f"# format: {FORMAT}\n")
    for key in _SCALARS:
        head, _, tail = key.partition(".")
        v = d.get(head) if not tail else (d.get(head) or {}).get(tail)
        if v is not None:
            out.write(f"# {key}: {json.dumps(v)}\n")
    cols = _columns(m)
    w = csv.writer(out, lineterminator="\n")
    w.writerow(cols)
    for row in zip(*cols.values()):
        w.writerow([repr(float(v)) for v in row])
    return out.getvalue()


def from_csv(text: str) -> MeasuredLift:
    """Parse the CSV variant (raises ValueError or pydantic.ValidationError naming the column)."""
    lines = text.splitlines()
    meta: dict = {}
    i = 0
    while i < len(lines) and lines[i].startswith("#"):
        key, _, val = lines[i][1:].partition(":")
        key, val = key.strip(), val.strip()
        if key != "format":
            if key not in _SCALARS:
                raise ValueError(f"unknown metadata line '# {key}:' (known: {', '.join(_SCALARS)})")
            head, _, tail = key.partition(".")
            try:
                v = json.loads(val)
            except json.JSONDecodeError:
                raise ValueError(f"metadata '# {key}:' is not a JSON value: {val!r}") from None
            if tail:
                meta.setdefault(head, {})[tail] = v
            else:
                meta[head] = v
        elif val != FORMAT:
            raise ValueError(f"format must be {FORMAT}, got {val}")
        i += 1
    rows = list(csv.reader(lines[i:]))
    if not rows:
        raise ValueError("no header row")
    header, body = [h.strip() for h in rows[0]], [r for r in rows[1:] if r]
    cols: dict[str, list[float]] = {h: [] for h in header}
    for r_no, r in enumerate(body, start=2):
        if len(r) != len(header):
            raise ValueError(f"row {r_no} has {len(r)} values, the header has {len(header)}")
        for h, v in zip(header, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                raise ValueError(f"column {h}, row {r_no}: not a number: {v!r}") from None
    return MeasuredLift.model_validate({**meta, **_fields_from_columns(cols)})


def _fields_from_columns(cols: dict[str, list[float]]) -> dict:
    data: dict = {}
    used = set()

    def take(name):
        used.add(name)
        return cols[name]

    if "t_s" not in cols:
        raise ValueError("column t_s is required")
    data["t_s"] = take("t_s")
    pts = {p: [list(xy) for xy in zip(take(f"{p}_x_m"), take(f"{p}_y_m"))]
           for p in JOINT_POINTS + FOOT_POINTS if f"{p}_x_m" in cols and f"{p}_y_m" in cols}
    segs = {s: take(f"{s}_angle_deg") for s in SEGMENTS if f"{s}_angle_deg" in cols}
    joints = {j: take(f"{j}_deg") for j in JOINTS if f"{j}_deg" in cols}
    for key, val in (("points", pts), ("body_angle_deg", segs), ("joint_angles_deg", joints)):
        if val:
            data[key] = val
    for key, (cx, cy) in (("box_com", ("box_com_x_m", "box_com_y_m")), ("grf_N", ("grf_x_N", "grf_y_N"))):
        if cx in cols and cy in cols:
            data[key] = [list(xy) for xy in zip(take(cx), take(cy))]
    if "cop_x_m" in cols:
        data["cop_x_m"] = take("cop_x_m")
    refs = {h[4:]: take(h) for h in cols if h.startswith("ref:")}
    if refs:
        data["reference_series"] = refs
    unknown = [h for h in cols if h not in used]
    if unknown:
        raise ValueError(f"unknown columns: {unknown}")
    return data
