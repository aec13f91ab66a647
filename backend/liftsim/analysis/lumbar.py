"""L5/S1 on the trunk segment, the trunk split there, and the net L5/S1 load top-down.

The body's trunk runs from the hip centres to the shoulder (de Leva's MIDH→MIDS trunk). It has
no lumbar joint, so L5/S1 is placed on it from published segment data:

- de Leva P (1996) J Biomech 29:1223, Table 4 (male), as reprinted by Dumas R & Wojtusch J
  (2018) "Estimation of the body segment inertial parameters for the rigid body biomechanical
  models used in motion analysis", Handbook of Human Motion, doi:10.1007/978-3-319-14418-4_147,
  Tables 2-4: trunk MIDS→MIDH 515.5 mm, 43.46 % of body mass; lower trunk (omphalion → hip
  centres) 145.7 mm, 11.17 %, COM 61.15 % of its length from the omphalion.
- Dumas R, Chèze L, Verriest J-P (2007) J Biomech 40:543, as reprinted in the same chapter:
  the pelvis runs from the lumbar joint centre to the hip centres, 93 mm (male). We take that
  lumbar joint centre as L5/S1 (the chapter names it the lumbar joint centre).

So L5/S1 sits 93/515.5 = 18.0 % of the trunk length above the hip, inside de Leva's lower
trunk (at 63.8 % of its length). The part of the trunk below L5/S1 is the lower trunk's mass
below that height, with the lower trunk's mass spread along its axis by the linear density
that reproduces its tabulated mass and COM (our assumption; de Leva gives no finer split):
20.4 % of the trunk mass, its COM 8.0 % of the trunk length above the hip. The part above
L5/S1 is the rest of the model's own trunk segment: mass and first moment about the hip are
conserved exactly (so gravity and linear inertia are the trunk's, and with L5/S1 at the hip
the split gives back the whole trunk); the part above keeps the whole trunk's radius of
gyration about its own COM. Conserving the second moment too is not possible for every body:
the seed's Table 3 trunk (0.325 kg·m², radius of gyration 13 % of its length against de
Leva's 35.8 %) is too compact to hold 20 % of its mass 5 cm above the hip. The part below is
a point mass.

Net load at L5/S1, Newton–Euler over everything above it (upper trunk part, head, both arms,
the box as a point mass at the wrist plus the model's grip, `model.box_grip_m`, with no rotation,
as in `liftsim.model.newton_euler`):
    F = Σ m_b (a_b − g),   M_P = Σ [I_b α_b + (r_b − r_P) × m_b (a_b − g)]
where F is what the body below pushes the body above with, and M_P its moment about +z. The
reported moment is −M_P, the sign of the hip's generalised torque (extension negative).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from liftsim.model.body import BODIES, JOINTS
from liftsim.model.newton_euler import link_kinematics

DE_LEVA_TRUNK_MM = 515.5  # MIDS→MIDH, male
DE_LEVA_TRUNK_MASS = 0.4346
DE_LEVA_LOWER_TRUNK = {"length_mm": 145.7, "mass": 0.1117, "com_from_top": 0.6115}  # OMPH→MIDH
DUMAS_2007_L5S1_ABOVE_HIP_MM = 93.0  # pelvis length, lumbar joint centre → hip centres, male
SOURCE = ("L5/S1 placed on the trunk 93 mm (Dumas et al. 2007 pelvis) of de Leva's 515.5 mm "
          "MIDH→MIDS trunk above the hip centres; trunk mass below it from de Leva's (1996) lower "
          "trunk; both as reprinted by Dumas & Wojtusch 2018 (Handbook of Human Motion, Tables 2-4)")


@dataclass(frozen=True)
class TrunkSplit:
    """Fractions of the model's trunk segment: L5/S1 and the COM of the part below it, as
    fractions of the trunk length above the hip; the part's mass as a fraction of the trunk's."""

    l5s1_frac: float
    lower_mass_frac: float
    lower_com_frac: float


def published_split(l5s1_above_hip_mm: float = DUMAS_2007_L5S1_ABOVE_HIP_MM) -> TrunkSplit:
    """The split at `l5s1_above_hip_mm` above the hip centres (on de Leva's trunk), with the
    lower trunk's linear density ρ(s) = a + b s fitted to its mass and COM (s from the hips)."""
    Lw = DE_LEVA_LOWER_TRUNK["length_mm"]
    x = l5s1_above_hip_mm / Lw
    if not 0.0 <= x <= 1.0:
        raise ValueError("L5/S1 must lie within de Leva's lower trunk")
    c = 1.0 - DE_LEVA_LOWER_TRUNK["com_from_top"]  # COM from the hips, fraction of Lw
    # unit mass on [0, 1]: a + b/2 = 1, a/2 + b/3 = c
    b = 12.0 * (c - 0.5)
    a = 1.0 - b / 2.0
    m = a * x + b * x ** 2 / 2.0
    mom = a * x ** 2 / 2.0 + b * x ** 3 / 3.0
    scale = Lw / DE_LEVA_TRUNK_MM
    return TrunkSplit(l5s1_frac=l5s1_above_hip_mm / DE_LEVA_TRUNK_MM,
                      lower_mass_frac=m * DE_LEVA_LOWER_TRUNK["mass"] / DE_LEVA_TRUNK_MASS,
                      lower_com_frac=(mom / m) * scale if m > 0 else 0.0)


def split_trunk(length_m: float, mass_kg: float, com_m: float, inertia_kgm2: float,
                split: TrunkSplit) -> dict[str, float]:
    """The trunk segment cut at L5/S1: the part above it, conserving the segment's mass and first
    moment about the hip, with the trunk's radius of gyration; the part below as a point mass."""
    s_L = split.l5s1_frac * length_m
    m_lo = split.lower_mass_frac * mass_kg
    c_lo = split.lower_com_frac * length_m
    m_up = mass_kg - m_lo
    c_up = (mass_kg * com_m - m_lo * c_lo) / m_up
    I_up = inertia_kgm2 * m_up / mass_kg
    return {"l5s1_from_hip_m": s_L, "lower_mass_kg": m_lo, "lower_com_m": c_lo,
            "upper_mass_kg": m_up, "upper_com_m": c_up, "upper_inertia_kgm2": I_up}


def body_params(model: dict[str, Any]) -> tuple[np.ndarray, dict[str, dict]]:
    """`body_param_vector` order from a result's `model.bodies`, and the bodies by name."""
    bodies = {b["name"]: b for b in model["bodies"]}
    p = [v for name in BODIES for v in (bodies[name]["length"], bodies[name]["mass"],
                                        bodies[name]["com"], bodies[name]["inertia"])]
    return np.asarray(p + [float(model.get("gravity", 9.81))]), bodies


def l5s1_load(q, qd, qdd, model: dict[str, Any], box_mass_kg: float, split: TrunkSplit) -> dict[str, np.ndarray]:
    """Net L5/S1 moment (N·m, hip sign convention), the force on the body above it resolved along
    the trunk axis (axial, compressive positive) and across it (shear, forward positive), and the
    L5/S1 point, per sample of (n, 5) joint angles, velocities and accelerations in radians."""
    p, bodies = body_params(model)
    g_vec = np.array([0.0, -float(p[-1])])
    tr = bodies["trunk"]
    cut = split_trunk(tr["length"], tr["mass"], tr["com"], tr["inertia"], split)
    kin = link_kinematics(q, qd, qdd, p)  # all samples at once: (n, ...) arrays
    phi, om, al = kin["phi"][:, 2], kin["omega"][:, 2, None], kin["alpha"][:, 2]
    u = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    nrm = np.stack([-u[:, 1], u[:, 0]], axis=-1)
    hip, a_hip = kin["joint_pos"][:, 2], kin["joint_acc"][:, 2]
    r_P = hip + cut["l5s1_from_hip_m"] * u
    c = cut["upper_com_m"]
    g = model.get("box_grip_m") or {"x": 0.0, "y": 0.0}  # results made before the grip: box at the wrist
    grip = np.array([float(g["x"]), float(g["y"])])
    parts = [  # (mass, position, acceleration, inertia, angular acceleration), per sample
        (cut["upper_mass_kg"], hip + c * u, a_hip + c * (al[:, None] * nrm - om ** 2 * u), cut["upper_inertia_kgm2"], al),
        (bodies["head"]["mass"], kin["body_pos"]["head"], kin["body_acc"]["head"], bodies["head"]["inertia"], al),
        (bodies["upper_arm"]["mass"], kin["body_pos"]["upper_arm"], kin["body_acc"]["upper_arm"],
         bodies["upper_arm"]["inertia"], kin["alpha"][:, 3]),
        (bodies["forearm"]["mass"], kin["body_pos"]["forearm"], kin["body_acc"]["forearm"],
         bodies["forearm"]["inertia"], kin["alpha"][:, 4]),
        (float(box_mass_kg), kin["joint_pos"][:, 5] + grip, kin["joint_acc"][:, 5], 0.0, 0.0),
    ]
    F, M = np.zeros((len(phi), 2)), np.zeros(len(phi))
    for m_b, r_b, a_b, I_b, al_b in parts:
        f_b = m_b * (a_b - g_vec)
        F += f_b
        r = r_b - r_P
        M += I_b * al_b + (r[:, 0] * f_b[:, 1] - r[:, 1] * f_b[:, 0])
    moment, axial, shear, point = -M, np.einsum("nc,nc->n", F, u), np.einsum("nc,nc->n", F, nrm), r_P
    return {"moment_Nm": moment, "axial_N": axial, "shear_N": shear, "point": point, "cut": cut}


def joint_states(traj: dict[str, Any]) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """(q, q̇, q̈) in radians, (n, 5), from a result's trajectory: the engine's own dense
    velocities and accelerations where given, else second-order finite differences over t."""
    t = np.asarray(traj["t"], dtype=float)
    q = np.radians(np.column_stack([traj["joint_angles_deg"][j] for j in JOINTS]))
    vel, acc = traj.get("joint_velocities_deg_s"), traj.get("joint_accelerations_deg_s2")
    if vel and acc:
        qd = np.radians(np.column_stack([vel[j] for j in JOINTS]))
        qdd = np.radians(np.column_stack([acc[j] for j in JOINTS]))
        return q, qd, qdd, "the trajectory's joint velocities and accelerations"
    qd = np.radians(np.column_stack([vel[j] for j in JOINTS])) if vel else np.gradient(q, t, axis=0, edge_order=2)
    qdd = np.gradient(qd, t, axis=0, edge_order=2)
    return q, qd, qdd, "finite differences of the trajectory over t (no accelerations in the result)"
