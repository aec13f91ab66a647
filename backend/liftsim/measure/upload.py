"""An uploaded recording, from bytes to what is stored: parse (importers.py), apply the
uploader's subject and box fields, validate, summarise (summary.py).

Pure and picklable both ways, so the API runs it in a worker process (api/parsing.py) with a
time and a memory budget: parsing never runs on the API's event loop.
"""

from __future__ import annotations

import json
from typing import Any

from pydantic import ValidationError

from liftsim.measure.format import MeasuredLift
from liftsim.measure.importers import MAX_C3D_CELLS, read_any
from liftsim.measure.summary import measurement_summary
from liftsim.problem.validation import validation_errors

Errors = list[dict[str, str]]


def parse_upload(fmt: str, raw: bytes, subject: dict[str, Any], box: dict[str, Any], name: str | None,
                 box_markers: tuple[str, ...] = (), max_c3d_cells: int = MAX_C3D_CELLS) -> tuple[dict | None, dict | None, Errors | None]:
    """(data, summary, None) for a readable recording, else (None, None, [{field, message}])."""
    kw: dict[str, Any] = {"box_markers": box_markers} if box_markers and fmt in ("trc", "c3d") else {}
    if fmt == "c3d":
        kw["max_cells"] = max_c3d_cells
    try:
        m = read_any(f"upload.{fmt}", raw, **kw)
    except ValidationError as exc:
        try:
            body = json.loads(raw) if fmt == "json" else None
        except ValueError:
            body = None
        return None, None, validation_errors(exc.errors(), body)
    except (ValueError, UnicodeDecodeError, RecursionError) as exc:
        return None, None, [{"field": "body", "message": str(exc)[:500]}]
    data = m.model_dump(mode="json", exclude_none=True)
    data["subject"] = {**data.get("subject", {}), **subject}
    if box:
        data["box"] = {**(data.get("box") or {}), **box}
    if name:
        data["name"] = name
    try:
        m = MeasuredLift.model_validate(data)
    except ValidationError as exc:
        return None, None, validation_errors(exc.errors(), data)
    return m.model_dump(mode="json", exclude_none=True), measurement_summary(m), None
