"""Importers for what motion labs export: OpenSim `.trc` (markers), `.mot`/`.sto`
(coordinates), C3D (markers, read with the `c3d` package). Each returns a `MeasuredLift`.

Markers become sagittal joint centres by `measure/markers.py`. OpenSim coordinates map to
LiftSim's q (model/body.py: flexion-positive, 0 = upright with the arms hanging) as:
- ankle = ankle_angle (dorsiflexion positive, the foot taken flat on the floor);
- knee = knee flexion: `knee_angle` is flexion-negative in the gait2392/2354 models and
  flexion-positive in Rajagopal et al. 2016; the sign whose values reach further positive is
  taken as flexion (a knee hyperextends by at most some 10°, flexes by tens of degrees);
- hip = hip_flexion − lumbar_extension (the rigid trunk carries the lumbar joint);
- shoulder = arm_flex; elbow = elbow_flex (0 where the model has no arm).
Angles in radians are converted when the header says `inDegrees=no`.
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from liftsim.measure.format import JOINTS, MeasuredLift, from_csv, from_json
from liftsim.measure.markers import joint_centres

UNIT_M = {"mm": 0.001, "cm": 0.01, "m": 1.0}


def _lift(t: np.ndarray, meta: dict[str, Any], **fields: Any) -> MeasuredLift:
    data = {"t_s": np.asarray(t, dtype=float).tolist(), **meta}
    for k, v in fields.items():
        if v is None:
            continue
        data[k] = {n: np.asarray(a).tolist() for n, a in v.items()} if isinstance(v, dict) else np.asarray(v).tolist()
    return MeasuredLift.model_validate(data)


def _from_markers(t, xyz, unit_m, meta, marker_set=None, up=None, box_markers=()) -> MeasuredLift:
    jc = joint_centres(xyz, unit_m, marker_set, up, tuple(box_markers))
    meta = dict(meta)
    meta.setdefault("source", "")
    meta["source"] = (meta["source"] + f" [markers: {jc['marker_set']}; forward {np.round(jc['axes']['forward'], 3).tolist()}, "
                      f"up {np.round(jc['axes']['up'], 3).tolist()}]").strip()[:2000]
    ok = np.all([np.all(np.isfinite(p), axis=1) for p in jc["points"].values()], axis=0)
    if jc["box_com"] is not None:
        ok &= np.all(np.isfinite(jc["box_com"]), axis=1)
    if ok.sum() < 3:
        raise ValueError("fewer than 3 frames have every joint-centre marker")
    pts = {k: v[ok] for k, v in jc["points"].items()}
    return _lift(np.asarray(t)[ok], meta, points=pts, box_com=None if jc["box_com"] is None else jc["box_com"][ok])


def read_trc(text: str, meta: dict[str, Any] | None = None, **kw) -> MeasuredLift:
    """OpenSim marker file (PathFileType 4): line 2-3 rate and units, line 4 the marker names,
    line 5 the X/Y/Z labels, then `Frame# Time x1 y1 z1 ...`; blank cells are missing."""
    lines = text.splitlines()
    if len(lines) < 6 or not lines[0].startswith("PathFileType"):
        raise ValueError("not a .trc file: the first line must start with PathFileType")
    keys, vals = lines[1].split("\t"), lines[2].split("\t")
    info = dict(zip([k.strip() for k in keys], [v.strip() for v in vals]))
    unit = info.get("Units", "mm").lower()
    if unit not in UNIT_M:
        raise ValueError(f".trc Units must be one of {sorted(UNIT_M)}, got {unit!r}")
    names = [n.strip() for n in lines[3].split("\t")[2:] if n.strip()]
    rows = []
    for ln in lines[5:]:
        if not ln.strip():
            continue
        cells = ln.split("\t")
        rows.append([float(c) if c.strip() else np.nan for c in cells[: 2 + 3 * len(names)]]
                    + [np.nan] * max(0, 2 + 3 * len(names) - len(cells)))
    a = np.asarray(rows, dtype=float)
    xyz = {n: a[:, 2 + 3 * i: 5 + 3 * i] for i, n in enumerate(names)}
    return _from_markers(a[:, 1], xyz, UNIT_M[unit], meta or {}, **kw)


MAX_FRAMES = 100_000  # MeasuredLift.t_s's longest
MAX_C3D_CELLS = 10_000_000  # declared frames x markers read at most (about 200 MB as the reader's float arrays)


def check_c3d_declared(r, n_bytes: int, max_cells: int = MAX_C3D_CELLS) -> None:
    """Refuse a C3D whose header declares more than the file holds, before any frame is read:
    the reader loops over every declared frame, so a small file declaring 10^9 empty frames
    would keep it busy for hours."""
    frames, markers = int(r.frame_count), int(r.point_used)
    if markers <= 0:
        raise ValueError(f"C3D declares no markers (POINT:USED = {markers}): nothing to read")
    if not 3 <= frames <= MAX_FRAMES:
        raise ValueError(f"C3D declares {frames} frames (first {r.first_frame}, last {r.last_frame}); "
                         f"a recording has 3 to {MAX_FRAMES}")
    if frames * markers > max_cells:
        raise ValueError(f"C3D declares {frames} frames x {markers} markers = {frames * markers} samples; "
                         f"at most {max_cells} are read")
    word_bytes = 4 if r.point_scale < 0 else 2  # negative POINT:SCALE: float storage
    analog = int(r.analog_used) * (int(r.analog_per_frame) if r.analog_used else 0)
    frame_bytes = 4 * markers * word_bytes + analog * word_bytes
    held = n_bytes - (int(r.header.data_block) - 1) * 512
    if frames * frame_bytes > held:
        raise ValueError(f"C3D declares {frames} frames of {frame_bytes} bytes ({frames * frame_bytes} bytes) "
                         f"but holds {max(held, 0)} bytes of frame data")


def read_c3d(data: bytes, meta: dict[str, Any] | None = None, max_cells: int = MAX_C3D_CELLS, **kw) -> MeasuredLift:
    """C3D markers (the `c3d` package reads the file; residual < 0 marks a missing sample).
    Force-plate analog channels are not read."""
    import c3d as c3dlib

    r = c3dlib.Reader(io.BytesIO(data))
    check_c3d_declared(r, len(data), max_cells)
    labels = [s.strip() for s in r.point_labels]
    unit = (r.get("POINT:UNITS").string_value.strip().lower() if r.get("POINT:UNITS") else "mm")
    if unit not in UNIT_M:
        raise ValueError(f"C3D POINT:UNITS must be one of {sorted(UNIT_M)}, got {unit!r}")
    frames = [p for _, p, _ in r.read_frames(copy=True)]
    P = np.asarray(frames, dtype=float)  # (n, markers, 5): x, y, z, residual, cameras
    P[P[:, :, 3] < 0, :3] = np.nan
    t = (np.arange(len(P)) + (r.first_frame - 1)) / float(r.point_rate)
    xyz = {n: P[:, i, :3] for i, n in enumerate(labels) if n}
    return _from_markers(t, xyz, UNIT_M[unit], meta or {}, **kw)


def _storage_table(text: str) -> tuple[dict[str, str], list[str], np.ndarray]:
    lines = text.splitlines()
    try:
        end = next(i for i, ln in enumerate(lines) if ln.strip().lower() == "endheader")
    except StopIteration:
        raise ValueError("not a .mot/.sto file: no 'endheader' line") from None
    header = {}
    for ln in lines[:end]:
        if "=" in ln:
            k, _, v = ln.partition("=")
            header[k.strip()] = v.strip()
    cols = lines[end + 1].split()
    rows = [[float(c) for c in ln.split()] for ln in lines[end + 2:] if ln.strip()]
    return header, cols, np.asarray(rows, dtype=float)


def _side(cols: list[str], base: str) -> str | None:
    for c in (base + "_r", base, base + "_l"):
        if c in cols:
            return c
    return None


def read_storage(text: str, meta: dict[str, Any] | None = None) -> MeasuredLift:
    """OpenSim coordinates (.mot or .sto) to joint angles (right side where both exist)."""
    header, cols, a = _storage_table(text)
    if "time" not in cols:
        raise ValueError(".mot/.sto needs a 'time' column")
    deg = header.get("inDegrees", "yes").lower() != "no"
    col = {c: a[:, i] * (1.0 if deg else 180.0 / np.pi) for i, c in enumerate(cols)}
    zero = np.zeros(len(a))
    need = {"ankle": "ankle_angle", "knee": "knee_angle", "hip": "hip_flexion"}
    found = {k: _side(cols, v) for k, v in need.items()}
    if any(v is None for v in found.values()):
        raise ValueError(f".mot/.sto misses coordinates {[need[k] for k, v in found.items() if v is None]}")
    knee = col[found["knee"]]
    knee = knee if knee.max() >= -knee.min() else -knee
    lumbar = col.get("lumbar_extension", zero)
    q = {
        "ankle": col[found["ankle"]],
        "knee": knee,
        "hip": col[found["hip"]] - lumbar,
        "shoulder": col[_side(cols, "arm_flex")] if _side(cols, "arm_flex") else zero,
        "elbow": col[_side(cols, "elbow_flex")] if _side(cols, "elbow_flex") else zero,
    }
    return _lift(col["time"], meta or {}, joint_angles_deg={j: q[j] for j in JOINTS})


def read_any(filename: str, data: bytes, meta: dict[str, Any] | None = None, **kw) -> MeasuredLift:
    """Dispatch on the file name's extension: .json, .csv, .trc, .mot, .sto, .c3d."""
    from pydantic import ValidationError

    ext = filename.rsplit(".", 1)[-1].lower() if "." in filename else ""
    if ext not in ("json", "csv", "trc", "mot", "sto", "c3d"):
        raise ValueError(f"unknown file type {ext!r}: expected json, csv, trc, mot, sto or c3d")
    try:
        if ext == "c3d":
            return read_c3d(data, meta, **kw)
        text = data.decode("utf-8-sig")
        if ext == "json":
            return from_json(text)
        if ext == "csv":
            return from_csv(text)
        if ext == "trc":
            return read_trc(text, meta, **kw)
        return read_storage(text, meta)
    except (ValidationError, ValueError, MemoryError):
        raise
    except Exception as exc:  # a malformed file trips the parsers anywhere (struct, index, key errors)
        raise ValueError(f"not a readable .{ext} file: {type(exc).__name__}: {exc}"[:500]) from None
