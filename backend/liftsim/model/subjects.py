"""Subjects: the seed body, bodies scaled from stature and mass by a published table, and
explicit segment tables (task field `subject`, backend/liftsim/problem/task.py).

Model mapping (all tables)
- The chain's links are shank, thigh, trunk, upper arm, forearm; the head rides on the trunk
  (base at the shoulder point; docs/contract.md, Conventions). The seed's Table 3 limb rows are both limbs
  together (its shank/thigh/arm masses are ≈ 2× a single limb relative to its trunk), so the
  leg and arm rows are doubled here: mass ×2 and inertia ×2 (both limbs share one sagittal
  projection, so the doubled inertia about the common COM is exact).
- `com` is measured from the chain-proximal joint (docs/contract.md, Conventions): ankle for the shank, knee for the
  thigh, hip for the trunk, shoulder point for the head, shoulder for the upper arm, elbow for
  the forearm. Tables measure from their own origin landmark (the anatomically proximal end,
  or the top end for trunk and head), so com = length·(1 − fraction) where they differ.
- The hand is lumped into the forearm (the wrist holds the box; the hand lies along the
  forearm axis beyond the wrist). The feet stand still on the floor and are not in the chain:
  their mass (2 × foot fraction, 2.74 % de Leva, 2.9 % Winter) is left out, so
  Σ model.bodies = mass_kg · (1 − feet fraction). `scaled_mass_accounting` reports it.
- Inertia about the COM for sagittal-plane rotation = mass · (r · length)².
- Measured lengths (`segments_m`, any of the five chain segments) replace the stature-scaled
  ones; COM and r stay the table's fractions, now of the measured length; masses stay fractions
  of the body mass.
- Heel, toe and ankle height: `body.foot_geometry(stature)` (Winter Fig. 4.1), the same helper
  the seed body uses. Ranges of motion: the seed body's (AAOS) here; a task applies its own set
  (`ranges`, body.RANGE_SETS) through problem.task.task_body. Torque limits: the engine's
  `body.strength_scaled_limits(mass_kg, stature_m)` (the Robert et al. 2013 set scaled by
  body weight × height, as for the seed body), with the subject's whole body mass.
"""

from __future__ import annotations

from typing import Any

from liftsim.model.body import BODIES, SEED_BODY, BodyModel, Segment, foot_geometry, strength_scaled_limits

# ---------------------------------------------------------------------------------------------
# de Leva P. (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters.
# J Biomech 29(9):1223-1230, Table 4, MALE. Mean stature 1741 mm, mean mass 73.0 kg.
# Columns: origin→other landmark, mean length (mm), mass (% body mass), CM (% of length from the
# origin landmark), r (% of length) about the transverse (medio-lateral) axis, i.e. the axis of
# sagittal-plane rotation. Rows marked "alt." are Table 4's alternative endpoint definitions,
# chosen because their landmarks are our joint centres.
#   segment    landmarks          length  mass%  CM%    r_trans%
#   head       VERT→CERV (alt.)   242.9   6.94   50.02  31.5
#   trunk      MIDS→MIDH (alt.)   515.5   43.46  43.10  35.8
#   upper_arm  SJC→EJC            281.7   2.71   57.72  26.9
#   forearm    EJC→WJC            268.9   1.62   45.74  26.5
#   hand       WJC→MET3           86.2    0.61   79.00  51.3
#   thigh      HJC→KJC            422.2   14.16  40.95  32.9
#   shank      KJC→AJC (alt.)     440.3   4.33   43.95  24.6
#   foot       HEEL→TTIP          258.1   1.37   44.15  (not in the chain)
# Segment lengths: the table's own mean lengths scaled by stature/1741 mm, so the CM and r
# fractions apply to the lengths they were measured on.
DE_LEVA_1996_STATURE_MM = 1741.0
DE_LEVA_1996_MALE: dict[str, tuple[float, float, float, float]] = {
    # name: (length_mm, mass_fraction, cm_fraction_from_origin, r_fraction)
    "head": (242.9, 0.0694, 0.5002, 0.315),
    "trunk": (515.5, 0.4346, 0.4310, 0.358),
    "upper_arm": (281.7, 0.0271, 0.5772, 0.269),
    "forearm": (268.9, 0.0162, 0.4574, 0.265),
    "hand": (86.2, 0.0061, 0.7900, 0.513),
    "thigh": (422.2, 0.1416, 0.4095, 0.329),
    "shank": (440.3, 0.0433, 0.4395, 0.246),
    "foot": (258.1, 0.0137, 0.4415, 0.257),
}

# ---------------------------------------------------------------------------------------------
# Winter D.A. (2009) Biomechanics and Motor Control of Human Movement, 4th ed., Wiley.
# Table 4.1 (mass fraction, COM / segment length from the proximal end, radius of gyration /
# segment length about the COM) and Fig. 4.1 (segment lengths as fractions of stature H,
# after Drillis & Contini 1966).
#   segment          Table 4.1 definition                   mass    COM(prox)  r_cg   length (Fig 4.1)
#   head & neck      C7-T1 & 1st rib → ear canal            0.081   1.000      0.495  0.182 H (shoulder→vertex)
#   trunk            greater trochanter → glenohumeral      0.497   0.50       —(a)   0.288 H (0.818 − 0.530)
#   upper arm        glenohumeral → elbow                   0.028   0.436      0.322  0.186 H
#   forearm & hand   elbow → ulnar styloid                  0.022   0.682      0.468  0.146 H
#   thigh            greater trochanter → femoral condyles  0.100   0.433      0.323  0.245 H (0.530 − 0.285)
#   leg (shank)      femoral condyles → medial malleolus    0.0465  0.433      0.302  0.246 H (0.285 − 0.039)
#   foot             lateral malleolus → head metatarsal II 0.0145  0.50       0.475  (not in the chain)
# (a) Table 4.1 gives no radius of gyration for the trunk alone; we borrow de Leva's MIDS→MIDH
#     transverse value 0.358 (documented fill-in).
# Head & neck: its COM is at the ear canal (fraction 1.000 of C7→ear canal). Fig. 4.1 marks
# 0.936 H at eye level, which we take as the ear-canal height, and the C7 base at the shoulder
# point (0.818 H): COM 0.118 H above the shoulder point; r_cg = 0.495 × 0.118 H.
WINTER_2009: dict[str, tuple[float, float, float, float]] = {
    # name: (length_over_H, mass_fraction, com_fraction_from_proximal, r_fraction)
    "head": (0.182, 0.081, 0.118 / 0.182, 0.495 * 0.118 / 0.182),
    "trunk": (0.288, 0.497, 0.50, 0.358),
    "upper_arm": (0.186, 0.028, 0.436, 0.322),
    "forearm": (0.146, 0.022, 0.682, 0.468),  # forearm & hand row: the hand is included
    "thigh": (0.245, 0.100, 0.433, 0.323),
    "shank": (0.246, 0.0465, 0.433, 0.302),
    "foot": (0.152, 0.0145, 0.50, 0.475),
}

BILATERAL = ("shank", "thigh", "upper_arm", "forearm")
# table origin landmark at the chain-distal end: com from the chain-proximal joint = L·(1 − f)
_FROM_FAR_END = {"de_leva_1996": ("head", "trunk", "thigh", "shank"),
                 "winter_2009": ("trunk", "thigh", "shank")}

TABLES = ("de_leva_1996", "winter_2009")


def _segment(name, length, mass, com, r_frac, bilateral=True) -> Segment:
    k = 2.0 if (bilateral and name in BILATERAL) else 1.0
    return Segment(name, float(length), k * mass, float(com), k * mass * (r_frac * length) ** 2)


def _de_leva(stature_m: float, mass_kg: float, lengths_m: dict | None = None) -> list[Segment]:
    scale = stature_m * 1000.0 / DE_LEVA_1996_STATURE_MM
    lengths_m = lengths_m or {}
    segs = {}
    for name in ("head", "trunk", "upper_arm", "thigh", "shank"):
        L_mm, mf, cf, rf = DE_LEVA_1996_MALE[name]
        L = float(lengths_m.get(name, L_mm * scale / 1000.0))
        com = L * (1.0 - cf) if name in _FROM_FAR_END["de_leva_1996"] else L * cf
        segs[name] = _segment(name, L, mf * mass_kg, com, rf)
    # forearm + hand (one limb), hand COM beyond the wrist along the forearm axis
    Lf_mm, mff, cff, rff = DE_LEVA_1996_MALE["forearm"]
    Lh_mm, mfh, cfh, rfh = DE_LEVA_1996_MALE["hand"]
    # a measured forearm keeps the stature-scaled hand (the wrist is the last joint centre)
    Lf, Lh = float(lengths_m.get("forearm", Lf_mm * scale / 1000.0)), Lh_mm * scale / 1000.0
    mf_kg, mh_kg = mff * mass_kg, mfh * mass_kg
    cf_m, ch_m = cff * Lf, Lf + cfh * Lh
    m1 = mf_kg + mh_kg
    c1 = (mf_kg * cf_m + mh_kg * ch_m) / m1
    i1 = (mf_kg * (rff * Lf) ** 2 + mf_kg * (cf_m - c1) ** 2
          + mh_kg * (rfh * Lh) ** 2 + mh_kg * (ch_m - c1) ** 2)  # parallel axis about c1
    segs["forearm"] = Segment("forearm", Lf, 2.0 * m1, c1, 2.0 * i1)
    return [segs[b] for b in BODIES]


def _winter(stature_m: float, mass_kg: float, lengths_m: dict | None = None) -> list[Segment]:
    segs = []
    for name in BODIES:
        lf, mf, cf, rf = WINTER_2009[name]
        L = float((lengths_m or {}).get(name, lf * stature_m))
        com = L * (1.0 - cf) if name in _FROM_FAR_END["winter_2009"] else L * cf
        segs.append(_segment(name, L, mf * mass_kg, com, rf))
    return segs


def _as_dict(subject: Any) -> Any:
    # model ← problem: this module never imports the task schema; pydantic objects are dumped
    return subject.model_dump() if hasattr(subject, "model_dump") else subject


def scaled_mass_accounting(subject: Any) -> dict[str, float]:
    """How a scaled subject's mass is split: bodies in the chain vs. the (stationary) feet."""
    s = _as_dict(subject)
    table = s.get("table", "de_leva_1996")
    foot = DE_LEVA_1996_MALE["foot"][1] if table == "de_leva_1996" else WINTER_2009["foot"][1]
    feet_kg = 2.0 * foot * float(s["mass_kg"])
    return {"mass_kg": float(s["mass_kg"]), "feet_kg": feet_kg, "chain_kg": float(s["mass_kg"]) - feet_kg}


def _scaled(s: dict) -> BodyModel:
    table = s.get("table", "de_leva_1996")
    if table not in TABLES:
        raise ValueError(f"subject.table: unknown segment table {table!r}; expected one of {TABLES}")
    stature, mass = float(s["stature_m"]), float(s["mass_kg"])
    if not (stature > 0 and mass > 0):
        raise ValueError("subject.stature_m and subject.mass_kg must be positive")
    build = {"de_leva_1996": _de_leva, "winter_2009": _winter}[table]
    # measured lengths (subject.segments_m) replace the scaled ones; the COM and radius-of-gyration
    # fractions then apply to the measured length, masses stay fractions of mass_kg
    segs = tuple(build(stature, mass, s.get("segments_m")))
    heel_x, toe_x, ankle_h = foot_geometry(stature)
    # strength follows the person's body mass (feet included), as body.strength_scaled_limits
    # does for the seed's Table 3 body
    return SEED_BODY.with_segments(segs, heel_x=heel_x, toe_x=toe_x, ankle_height=ankle_h,
                                   joint_torque_limits_Nm=strength_scaled_limits(mass, stature))


def _explicit(s: dict) -> BodyModel:
    table = s["segments"]
    missing = set(BODIES) - set(table)
    if missing:
        raise ValueError(f"subject.segments: missing segments {sorted(missing)}")
    segs = tuple(Segment(b, *(float(table[b][k]) for k in ("length", "mass", "com", "inertia")))
                 for b in BODIES)
    changes = {k: float(s[k]) for k in ("heel_x", "toe_x") if s.get(k) is not None}
    return SEED_BODY.with_segments(segs, **changes)


def body_for_subject(subject: Any) -> BodyModel:
    """The BodyModel of a task's `subject`: "seed", a ScaledSubject or an ExplicitSubject of
    liftsim.problem.task (or the equivalent JSON dict; validation is the task schema's job)."""
    s = _as_dict(subject)
    if s == "seed":
        return SEED_BODY
    if isinstance(s, dict) and "stature_m" in s:
        return _scaled(s)
    if isinstance(s, dict) and "segments" in s:
        return _explicit(s)
    raise ValueError(f"subject: expected \"seed\", a scaled subject (stature_m, mass_kg, table) or "
                     f"an explicit segments table, got {subject!r}")
