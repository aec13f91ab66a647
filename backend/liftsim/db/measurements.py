"""Stored measurements: the columns computed at upload, the per-owner quotas, removal.

Quotas are checked in the inserting transaction: SQLite's write transactions are serialised
(BEGIN IMMEDIATE, db/engine.py) and PostgreSQL takes a per-owner advisory lock, so two
concurrent uploads cannot both pass the last free place.
"""

from __future__ import annotations

import json
from typing import Any

from sqlalchemy import delete, func, select, text
from sqlalchemy.orm import Session

from liftsim.db.models import Measurement


class QuotaExceeded(Exception):
    """`limit` names the setting; `status` is 429 (count) or 413 (bytes)."""

    def __init__(self, message: str, limit: str, status: int):
        super().__init__(message)
        self.limit, self.status = limit, status


def encoded(data: dict[str, Any]) -> str:
    """Compact JSON, ASCII only (so its length is its size in bytes): as stored and as counted."""
    return json.dumps(data, separators=(",", ":"))


def summary_columns(data: dict[str, Any], summary: dict[str, Any], data_text: str | None = None) -> dict[str, Any]:
    """The columns stored beside `data` (`data_text`: its encoding, when already made)."""
    return {"source": data.get("source"), "n_samples": summary["n_samples"],
            "duration_s": summary["duration_s"], "data_bytes": len(data_text if data_text is not None else encoded(data)),
            "summary": summary}


def insert_within_quota(session: Session, row: Measurement, max_count: int, max_bytes: int) -> None:
    if session.get_bind().dialect.name == "postgresql":
        session.execute(text("SELECT pg_advisory_xact_lock(hashtext(:k))"), {"k": f"measurements:{row.owner}"})
    count, used = session.execute(select(func.count(), func.coalesce(func.sum(Measurement.data_bytes), 0))
                                  .where(Measurement.owner == row.owner)).one()
    if count >= max_count:
        raise QuotaExceeded(f"you have {count} measurements, the most kept per user is {max_count}; "
                            "delete some (DELETE /measurements/{id})", "max_measurements_per_user", 429)
    if used + row.data_bytes > max_bytes:
        raise QuotaExceeded(f"this recording ({row.data_bytes} bytes) would bring your measurements to "
                            f"{used + row.data_bytes} bytes, over the {max_bytes} bytes kept per user",
                            "max_measurement_bytes_per_user", 413)
    session.add(row)


def delete_owned(session: Session, measurement_id: str, owner: str) -> bool:
    res = session.execute(delete(Measurement).where(Measurement.id == measurement_id, Measurement.owner == owner)
                          .execution_options(synchronize_session=False))
    return res.rowcount > 0
