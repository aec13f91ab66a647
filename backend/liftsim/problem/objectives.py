"""Objective library, selected by `task.objective` (no transcription here).

Every objective is a weighted sum of normalised running costs, evaluated per time point:
    ankle term        (τ_ankle / s_ankle)²        seed eq. (14): the ankle-torque stability index
    effort term       Σ_i (τ_i / s_i)²            dynamic effort, Iowa predictive dynamics
                                                   (Xiang et al. 2010, Int J Numer Meth Eng 83:1)
    acceleration term Σ_i (q̈_i T²)²              smoothness regulariser (dimensionless)
    posture term      Σ_i (q_i / r_i)²            deviation from the neutral posture (q = 0:
                                                   upright, arms hanging), each joint's angle
                                                   over its range of motion r_i = q_U − q_L: the
                                                   normalised "joint displacement" of the
                                                   discomfort function of Marler, Rahmatalla,
                                                   Shanahan & Abdel-Malek 2005 (SAE 2005-01-2680)
                                                   with equal joint weights
    low-back term     (τ_hip / (s_hip · 234/380))²  the hip torque against the lumbar spine's
                                                   extension strength, which carries the same
                                                   moment (Robert et al. 2013, Table 1)
    placement term    s · Σ_i (q_i / r_i)²        the posture term with a weight that rises with
                                                   normalised time s = t/T, from 0 at lift-off to
                                                   1 at placement: a phase-dependent weight, as
                                                   inverse-optimal-control studies of reaching
                                                   and lifting fit (docs/engine.md, "Objective")
    limit term        Σ_i (2 (q_i − c_i) / r_i)¹⁰  near the range limits (c_i the middle of the
                                                   range): ≈ 0 over the middle of a range, 1 at a
                                                   limit; the penalty the same discomfort
                                                   function adds where a joint nears its limit
with s_i = max(|τ_lb,i|, |τ_ub,i|) the torque-limit magnitude. The weights are NLP parameters
(P["weights"], in the order of TERMS), so ankle_torque, dynamic_effort, weighted combinations
and the calibrated preset (liftsim.calibrate) share one compiled solver; only
`tma_constraint` (effort + heel ≤ TMA ≤ toe, the prior approach the seed argues against) adds
constraints and so has its own structure.

Non-uniqueness (docs/engine.md, "Non-uniqueness of the seed objective"): the ankle term alone has many near-zero minimisers
(different motions, objective values within a few per cent), and the arm joints barely enter
any torque objective. So every objective carries a small, reported secondary term: for
`ankle_torque` a 0.1-weighted effort term, and for all a 1e-4-weighted acceleration term.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from liftsim.problem.default_weights import HUMAN_LIFT_WEIGHTS
from liftsim.problem.params import param

TERMS = ("ankle_torque", "dynamic_effort", "joint_acceleration", "neutral_posture", "joint_limits",
         "placement_posture", "low_back")
# The model's hip carries the moment of the hip and of the lumbar spine in series; the lumbar
# spine's extension strength, 234 N·m against the hips' 2 × 190 (Robert, Causse & Monnier 2013,
# J Biomech 46:2220, Table 1), is the weaker link (model/body.py strength_scaled_limits scales both)
LUMBAR_OVER_HIP_EXTENSION = 234.0 / 380.0
CALIBRATED_PRESET = Path(__file__).resolve().parent.parent / "calibrate" / "calibrated.json"

SECONDARY_EFFORT_WEIGHT = 0.1
SECONDARY_ACCEL_WEIGHT = 1e-4
# HUMAN_LIFT_WEIGHTS: the default preset's objective (problem/default_weights.py says how they were chosen)


@dataclass(frozen=True)
class ObjectiveSpec:
    name: str  # "ankle_torque" | "dynamic_effort" | "tma_constraint" | "weighted" | "calibrated" | "calibration"
    w_ankle: float
    w_effort: float
    w_accel: float
    tma_constraint: bool
    secondary_term: dict  # the regularising terms added to what the user asked for
    w_posture: float = 0.0
    w_limits: float = 0.0
    w_placement: float = 0.0
    w_low_back: float = 0.0

    @property
    def family(self) -> str:
        """Structure-key component: constraints differ only for tma_constraint."""
        return "tma_constraint" if self.tma_constraint else "weighted"

    @property
    def weights(self) -> tuple[float, ...]:
        """P["weights"], in the order of TERMS."""
        return (self.w_ankle, self.w_effort, self.w_accel, self.w_posture, self.w_limits, self.w_placement,
                self.w_low_back)

    def reported_weights(self) -> dict[str, float]:
        """`solver.objective_weights`: the posture and limit weights only where they are used."""
        out = dict(zip(TERMS[:3], self.weights[:3]))
        for k, w in zip(TERMS[3:], self.weights[3:]):
            if w:
                out[k] = w
        return out


@lru_cache(maxsize=1)
def calibrated_preset() -> dict:
    """The fitted preset (liftsim.calibrate; docs/measurements.md): weights, trials, fit."""
    return json.loads(CALIBRATED_PRESET.read_text())


def _secondary(w_effort_added: float) -> dict:
    terms = {"joint_acceleration": SECONDARY_ACCEL_WEIGHT}
    if w_effort_added:
        terms = {"dynamic_effort": w_effort_added, **terms}
    kind = "+".join(terms)
    return {"kind": kind, "weight": w_effort_added or SECONDARY_ACCEL_WEIGHT, "terms": terms}


def objective_spec(objective) -> ObjectiveSpec:
    wa = SECONDARY_ACCEL_WEIGHT
    if objective == "ankle_torque":
        w = SECONDARY_EFFORT_WEIGHT
        return ObjectiveSpec("ankle_torque", 1.0, w, wa, False, _secondary(w))
    if objective == "dynamic_effort":
        return ObjectiveSpec("dynamic_effort", 0.0, 1.0, wa, False, _secondary(0.0))
    if objective == "human_lift":
        w = HUMAN_LIFT_WEIGHTS
        return ObjectiveSpec("human_lift", 0.0, w["dynamic_effort"], w["joint_acceleration"], False,
                             {"kind": "none", "weight": 0.0, "terms": {}},
                             *(float(w.get(k, 0.0)) for k in TERMS[3:]))
    if objective == "tma_constraint":
        return ObjectiveSpec("tma_constraint", 0.0, 1.0, wa, True, _secondary(0.0))
    if objective == "calibrated":  # every weight fitted, none added
        w = calibrated_preset()["weights"]
        return ObjectiveSpec("calibrated", *(float(w.get(k, 0.0)) for k in TERMS[:3]), False,
                             {"kind": "none", "weight": 0.0, "terms": {}},
                             *(float(w.get(k, 0.0)) for k in TERMS[3:]))
    calibration = objective.get("calibration") if isinstance(objective, dict) else getattr(objective, "calibration", None)
    if calibration is not None:  # a calibration by name: the weights the API found for it
        used = objective.get("used") if isinstance(objective, dict) else getattr(objective, "used", None)
        if used is None:
            raise ValueError(f"objective.calibration: {calibration!r} was not looked up (the API resolves a "
                             "calibration's name; in the library give its weights: {\"weights\": ...})")
        w = dict(used["weights"] if isinstance(used, dict) else used.weights)
        spec = objective_spec({"weights": w})
        return ObjectiveSpec("calibration", *spec.weights[:3], False, spec.secondary_term, *spec.weights[3:])
    weights = objective.get("weights") if isinstance(objective, dict) else getattr(objective, "weights", None)
    if weights is None:
        raise ValueError(f"objective: unknown objective {objective!r}")
    w_a = float(weights.get("ankle_torque", 0.0))
    w_e = float(weights.get("dynamic_effort", 0.0))
    w_rest = [float(weights.get(k, 0.0)) for k in TERMS[3:]]
    added = 0.0
    if w_e == 0.0:  # same regularisation as the pure ankle objective, reported
        added = w_e = SECONDARY_EFFORT_WEIGHT * w_a
    secondary = _secondary(added)
    if "joint_acceleration" in weights:  # asked for, so not a secondary term
        wa = float(weights["joint_acceleration"])
        secondary = ({"kind": "dynamic_effort", "weight": added, "terms": {"dynamic_effort": added}} if added
                     else {"kind": "none", "weight": 0.0, "terms": {}})
    return ObjectiveSpec("weighted", w_a, w_e, wa, False, secondary, *w_rest)


def ankle_term(tau, P):
    return (tau[0] / param(P, "tau_scale")[0]) ** 2


def effort_term(tau, P):
    s = param(P, "tau_scale")
    return sum((tau[i] / s[i]) ** 2 for i in range(5))


def low_back_term(tau, P):
    return (tau[2] / (param(P, "tau_scale")[2] * LUMBAR_OVER_HIP_EXTENSION)) ** 2


def acceleration_term(qdd, P):
    T2 = param(P, "duration") ** 2
    return sum((qdd[i] * T2) ** 2 for i in range(5))


def _ranges(P):
    rom = param(P, "rom")
    return rom[:5], rom[5:]


def posture_term(q, P):
    lo, hi = _ranges(P)
    return sum((q[i] / (hi[i] - lo[i])) ** 2 for i in range(5))


def limit_term(q, P):
    lo, hi = _ranges(P)
    return sum((2 * (q[i] - (hi[i] + lo[i]) / 2) / (hi[i] - lo[i])) ** 10 for i in range(5))


def running_cost(tau, qdd, P, q=None, s=0.0):
    """Weighted running cost at one time point of normalised time s = t/T (weights from P, in
    the order of TERMS); the posture, limit and placement terms need q (without it they are
    left out). τ is the net torque, in every term: with passive tissue in the dynamics
    (problem/capacity.py) the limits take its active part, the effort does not. The ankle and
    low-back terms follow the net moment (the centre of pressure and the lumbar load do); an
    effort on the active part was measured to make the solve lean on the passive formula where
    it extrapolates (straight legs with the hip flexed at lift-off; docs/capacity.md)."""
    w = param(P, "weights")
    cost = w[0] * ankle_term(tau, P) + w[1] * effort_term(tau, P) + w[2] * acceleration_term(qdd, P)
    cost = cost + w[6] * low_back_term(tau, P)
    if q is None:
        return cost
    posture = posture_term(q, P)
    return cost + w[3] * posture + w[4] * limit_term(q, P) + w[5] * s * posture
