"""Torque-limit study (docs/engine.md, "Strength"): does the prediction respond to the load, and
what does the weight × height scaling of the strength do?

For the seed lift with box mass 4, 9 and 16 kg it solves, with the default settings otherwise:
- the default subject (1.70 m, 65 kg) under the corrected Robert et al. 2013 set (× 1, its own
  weight × height ratio), and under the set LiftSim used before its correction (hip at one
  joint's strength, knee extension 286 N·m);
- the seed preset (Table 3 body) under the corrected set × k for k = 1 (as published) and
  k = 1.569 (the body's weight × height ratio to the reference, the default scaling).
It prints success, the peak L5/S1-site compression, the peak torque share of its limit (which
joint), the end knee and hip angles and the peak hip torque.

Run: .venv/bin/python bench/study_limits.py (writes docs/figures/limits_study.md)
"""

from __future__ import annotations

import copy
from dataclasses import replace
from unittest import mock

import liftsim.problem.resolved as resolved_mod
import liftsim.solve as solve_mod
from liftsim.model.body import ROBERT_2013_TORQUE_LIMITS_NM
from liftsim.problem.errors import SolveFailed
from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK, task_body

PREVIOUS_LIMITS_NM = {"ankle": (-252.0, 252.0), "knee": (-286.0, 200.0), "hip": (-190.0, 185.0),
                      "shoulder": (-134.0, 184.0), "elbow": (-92.0, 154.0)}


def run(task: dict, limits: dict, k: float, label: str) -> None:
    body = replace(task_body(task), joint_torque_limits_Nm={j: (lo * k, hi * k) for j, (lo, hi) in limits.items()})
    for mass in (4.0, 9.0, 16.0):
        t = copy.deepcopy(task)
        t["box"]["mass"] = mass
        with mock.patch.object(resolved_mod, "task_body", lambda task: body):
            try:
                r, ok = solve_mod.solve_task(t), True
            except SolveFailed as exc:
                r, ok = exc.result, False
        peak = r["solver"]["peak_dense_torque_over_limit"]
        j = max(peak, key=peak.get)
        a = r["trajectory"]["joint_angles_deg"]
        hip = max(abs(v) for v in r["trajectory"]["joint_torques_Nm"]["hip"])
        comp = r["analysis"]["low_back"]["peak_compression_N"] if ok else float("nan")  # failed: no analysis
        print(f"| {label} | {mass:.0f} | {'yes' if ok else 'NO'} | {comp:.0f} | "
              f"{peak[j]:.2f} ({j}) | {a['knee'][-1]:.0f} / {a['hip'][-1]:.0f} | {hip:.0f} |", flush=True)


def main() -> None:
    print("| case | box kg | solved | peak compression N | peak τ/limit | end knee / hip ° | peak |τ_hip| N·m |")
    print("|---|---|---|---|---|---|---|")
    run(SEED_TASK, ROBERT_2013_TORQUE_LIMITS_NM, 1.0, "default subject, corrected set")
    run(SEED_TASK, PREVIOUS_LIMITS_NM, 1.0, "default subject, previous set")
    k_seed = task_body(SEED_PRESET_TASK).joint_torque_limits_Nm["ankle"][1] / 252.0
    run(SEED_PRESET_TASK, ROBERT_2013_TORQUE_LIMITS_NM, 1.0, "seed preset, corrected set × 1")
    run(SEED_PRESET_TASK, ROBERT_2013_TORQUE_LIMITS_NM, k_seed, f"seed preset, corrected set × {k_seed:.3f} (default)")
    run(SEED_PRESET_TASK, PREVIOUS_LIMITS_NM, k_seed, f"seed preset, previous set × {k_seed:.3f} (before)")


if __name__ == "__main__":
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import figures

    with figures.tee(figures.FIGURES / "limits_study.md", "Torque limits: does the prediction respond to the load?",
                     "The seed lift at 4, 9 and 16 kg: the default subject under the corrected and the previous limit set, "
                     "and the seed preset's Table 3 body under the set as published and scaled by weight × height "
                     "(docs/body.md, \"Strength\")."):
        main()
