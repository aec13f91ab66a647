"""A sweep job's name: the base task's name and its grid point in workplace terms (box mass in kg,
hands as NIOSH H and V in cm above the floor, durations in s), so nine jobs of a 3 × 3 sweep read
as nine different lifts in the jobs list."""

from __future__ import annotations

from typing import Any

from liftsim.export.columns import COLUMNS, display
from liftsim.problem.workplace import to_workplace

NAME_MAX = 200  # problem/task.py: name max_length
HANDS = {"start.x": ("start", "H_cm", "Start H"), "start.y": ("start", "V_cm", "Start V"),
         "end.x": ("end", "H_cm", "End H"), "end.y": ("end", "V_cm", "End V")}


def point_words(point: dict[str, float], task: dict[str, Any]) -> str:
    """"box mass 5 kg, End V 100 cm" for the grid point `point` of the normalised `task`."""
    wp = None
    parts = []
    for path, value in point.items():
        if path in HANDS:
            wp = wp or to_workplace(task)
            end, key, label = HANDS[path]
            parts.append(f"{label} {wp[end][key]:.0f} cm")
            continue
        c = COLUMNS.get(path)
        parts.append(f"{c.label.lower() if c else path} {display(path, value)}{' ' + c.unit if c and c.unit else ''}")
    return ", ".join(parts)


def point_name(base_name: str, point: dict[str, float], task: dict[str, Any]) -> str:
    return f"{base_name} · {point_words(point, task)}"[:NAME_MAX]
