"""The task's settings in plain words for the report: no code names, no JSON. What each word
stands for is in docs/engine.md (objectives, transcriptions) and docs/ergonomics.md."""

from __future__ import annotations

from typing import Any

TABLES = {"de_leva_1996": "de Leva (1996) segment proportions", "winter_2009": "Winter (2009) segment proportions"}
OBJECTIVES = {
    "ankle_torque": "least ankle torque, squared and summed over the lift (the seed's objective)",
    "dynamic_effort": "least joint torque, squared and summed over the joints and the lift",
    "tma_constraint": "least ankle torque with the body's centre of mass held between heel and toe",
    "calibrated": "weights calibrated to measured lifts",
}
LIMIT_CHECKS = {
    "adaptive": "torque limits checked along the whole motion",
    "nodes": "torque limits checked at the 10 sequence boundaries (as the seed)",
    "dense": "torque limits checked at the sequence boundaries and 27 fixed times between them",
}
TECHNIQUES = {
    "free": "technique left to the optimiser",
    "squat": "squat at lift-off (knees bent: stoop–squat index at most 30, 0 = full squat, 100 = full stoop)",
    "stoop": "stoop at lift-off (back bent: stoop–squat index at least 90, 0 = full squat, 100 = full stoop)",
}


def subject_words(subject: Any) -> str:
    if subject == "seed":
        return "the seed paper's body (its Table 3)"
    if isinstance(subject, dict) and "stature_m" in subject:
        return (f"{subject['stature_m']:.2f} m, {subject['mass_kg']:.0f} kg, "
                f"{TABLES.get(subject.get('table', 'de_leva_1996'), 'a published segment table')}")
    if isinstance(subject, dict):
        return "a segment table given with the task"
    return "1.70 m, 65 kg, de Leva (1996) segment proportions"  # the default person (problem/task.py)


def objective_words(objective: Any) -> str:
    if isinstance(objective, str):
        return OBJECTIVES.get(objective, objective.replace("_", " "))
    return "a weighted sum of effort terms"


def method_words(task: dict[str, Any]) -> str:
    tr = task.get("transcription") or {}
    if tr.get("kind") == "collocation":
        how = f"direct collocation on {tr.get('n_nodes', 60)} nodes"
    else:
        how = "the seed's method (5 control points per joint angle, 10 sequences)"
    checks = LIMIT_CHECKS.get(str(tr.get("limit_checks", "adaptive")), "")
    return f"{how}; {checks}" if checks and tr.get("kind") != "collocation" else how


def technique_words(technique: Any) -> str:
    return TECHNIQUES.get(str(technique or "free"), str(technique))
