"""Exports of a result: CSV of the dense trajectory, OpenSim .sto, one-page printable report.

The JSON export is the result itself (contract "Result").
"""

from __future__ import annotations

import csv
import io
from typing import Any

from liftsim.export.cells import neutralise
from liftsim.export.columns import csv_entry
from liftsim.export.report import report_html

JOINTS = ("ankle", "knee", "hip", "shoulder", "elbow")
POINTS = ("ankle", "knee", "hip", "shoulder", "elbow", "wrist")


def _joints(traj: dict[str, Any]) -> list[str]:
    return [j for j in JOINTS if j in traj["joint_angles_deg"]] + [j for j in traj["joint_angles_deg"] if j not in JOINTS]


def csv_columns(result: dict[str, Any]) -> list[tuple[str, list[float]]]:
    traj = result["trajectory"]
    cols: list[tuple[str, list[float]]] = [("t", traj["t"])]
    joints = _joints(traj)
    cols += [(f"{j}_angle_deg", traj["joint_angles_deg"][j]) for j in joints]
    cols += [(f"{j}_torque_Nm", traj["joint_torques_Nm"][j]) for j in joints]
    static = traj.get("joint_torques_static_Nm") or {}
    cols += [(f"{j}_static_torque_Nm", static[j]) for j in joints if j in static]
    cols.append(("tma", traj["tma"]))
    for p in [p for p in POINTS if p in traj["points"]]:
        xy = traj["points"][p]
        cols += [(f"{p}_x_m", [v[0] for v in xy]), (f"{p}_y_m", [v[1] for v in xy])]
    if traj.get("com"):
        cols += [("com_x_m", [v[0] for v in traj["com"]]), ("com_y_m", [v[1] for v in traj["com"]])]
    analysis = result["analysis"]  # every result carries one (solve.py)
    if (analysis.get("low_back") or {}).get("compression_N"):
        cols.append(("low_back_compression_N", analysis["low_back"]["compression_N"]))
    if (analysis.get("balance") or {}).get("margin_m"):
        cols.append(("balance_margin_m", analysis["balance"]["margin_m"]))
    n = len(traj["t"])
    for name, values in cols:
        if len(values) != n:
            raise ValueError(f"trajectory column {name} has {len(values)} samples, expected {n}")
    return cols


def to_csv(result: dict[str, Any], labels: bool = False) -> str:
    """One header row of machine keys (with `labels`, a second one of "label (unit)" from
    `liftsim.export.columns`), then one row per trajectory sample."""
    cols = csv_columns(result)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([neutralise(name) for name, _ in cols])
    if labels:
        w.writerow([neutralise(f"{e['label']} ({e['unit']})" if e["unit"] else e["label"])
                    for e in (csv_entry(name) for name, _ in cols)])
    for i in range(len(cols[0][1])):
        w.writerow([repr(float(values[i])) for _, values in cols])
    return buf.getvalue()


def to_sto(result: dict[str, Any]) -> str:
    """OpenSim Storage (.sto, version 1): time, joint angles (degrees) and joint moments.

    Column names: the coordinate names, and `<coordinate>_moment` (N·m) as OpenSim's inverse
    dynamics tool names generalised forces. The header says `inDegrees=yes`."""
    traj = result["trajectory"]
    joints = _joints(traj)
    names = ["time"] + joints + [f"{j}_moment" for j in joints]
    data = [traj["t"]] + [traj["joint_angles_deg"][j] for j in joints] + [traj["joint_torques_Nm"][j] for j in joints]
    n = len(traj["t"])
    name = (result.get("task") or {}).get("name") or "liftsim"
    # the title is the header's first line: no control or line-break character may split it
    name = neutralise(" ".join("".join(c if c.isprintable() else " " for c in str(name)).split()))
    lines = [f"{name} (LiftSim: joint angles and net joint moments)", "version=1",
             f"nRows={n}", f"nColumns={len(names)}", "inDegrees=yes", "endheader", "\t".join(map(neutralise, names))]
    for i in range(n):
        lines.append("\t".join(f"{float(col[i]):.8g}" for col in data))
    return "\n".join(lines) + "\n"


__all__ = ["to_csv", "to_sto", "report_html", "csv_columns"]
