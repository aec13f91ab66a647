"""One row of a sweep table, the same for the local runner and the API (GET /sweeps/{id})."""

from __future__ import annotations

from typing import Any

from liftsim.db.status import JobStatus
from liftsim.sweep.spec import SweepPoint

ROW_SUMMARY_KEYS = ("LI", "peak_compression_N", "peak_compression_pickup_N", "peak_compression_placement_N",
                    "min_cop_margin_m", "min_margin_m", "peak_torque_ratio", "capable_women_percent",
                    "capable_men_percent")  # of analysis.summary
ROW_COLUMNS = (*ROW_SUMMARY_KEYS, "success", "objective")  # a row's numbers, headline first (GET /sweeps/{id} `columns`)


def row_numbers(result: dict[str, Any] | None) -> dict[str, Any]:
    """A sweep row's numbers from a result (each None without one): the `ROW_SUMMARY_KEYS` of
    its `analysis.summary` and the solver's `success` and `objective`."""
    s = result["analysis"]["summary"] if result is not None else {}
    solver = (result or {}).get("solver") or {}
    return {**{k: s.get(k) for k in ROW_SUMMARY_KEYS}, "success": solver.get("success"), "objective": solver.get("objective")}


def row(point: SweepPoint, result: dict[str, Any] | None, *, job_id: str | None = None, status: str = JobStatus.succeeded,
        error: str | None = None) -> dict[str, Any]:
    """One row of the sweep table."""
    out: dict[str, Any] = {"index": point.index, "point": point.point, "job_id": job_id, "status": status,
                           **row_numbers(result), "error": error}
    if result is not None:
        out["solve_time_s"] = (result.get("solver") or {}).get("solve_time_s")
    return out
