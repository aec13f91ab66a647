"""Balance: how far the centre of pressure of body and box stays inside the feet (what the
result calls balance), and the seed's total moment arm of the body alone beside it.

Seed eq. (23): TMA(t) = (1/m_all) Σ m_i x_i(t), the COM x of the body's segments (the box is not
in it, as in the seed). Prior work the seed cites constrains heel_x <= TMA <= toe_x; the margin
is the distance to the nearer bound, positive inside the base of support, negative outside.

The TMA leaves out the load the hands hold, so a body that leans back against a box held ahead
of the toes has its TMA behind the heel while it stands perfectly well. What decides whether the
feet stay flat is the centre of pressure (CoP) of the ground reaction, which also carries the box
and the accelerations: with the feet static and not in the chain, the ground reaction R on the
chain (body and box) is Σ m_i a_i + M g ŷ, and its moment about the ankle, taken at the CoP
(x_p, −h) on the floor, is the moment the ankle joint passes to the shank, −τ_ankle (τ is the
generalised force of q_ankle, and q_ankle turns the shank clockwise):
    x_p R_y + h R_x = −τ_ankle   →   x_p = (−τ_ankle − h R_x) / R_y.
Still, with no accelerations, x_p is the COM x of body and box together (tested). The foot's own
weight is left out of R (the feet are not in the model).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def margin_m(tma_m: np.ndarray, heel_x: float, toe_x: float) -> np.ndarray:
    tma_m = np.asarray(tma_m, dtype=float)
    return np.minimum(tma_m - heel_x, toe_x - tma_m)


def cop_of(tau_ankle, R_x, R_y, ankle_height: float):
    """x_p from x_p R_y + h R_x = −τ_ankle (module doc): the ankle torque and the ground reaction
    on body and box, however they were found."""
    return (-np.asarray(tau_ankle) - ankle_height * np.asarray(R_x)) / np.asarray(R_y)


def place_words(x: float, heel: float, toe: float) -> str:
    """Where a centre of pressure x (m) is against the feet: "3.4 cm beyond the toe", "2.0 cm
    behind the heel" or, on the feet, "0.8 cm inside the toe" (the nearer end)."""
    if x > toe:
        return f"{100 * (x - toe):.1f} cm beyond the toe"
    if x < heel:
        return f"{100 * (heel - x):.1f} cm behind the heel"
    return f"{100 * min(x - heel, toe - x):.1f} cm inside the {'heel' if x - heel < toe - x else 'toe'}"


def centre_of_pressure(result: dict[str, Any]) -> dict[str, np.ndarray]:
    """CoP x (m, ankle frame) and the system (body and box) COM x over the dense trajectory,
    from the result JSON: segment and box COM accelerations by second differences in time."""
    traj, model = result["trajectory"], result["model"]
    t = np.asarray(traj["t"], dtype=float)
    g = float(model.get("gravity", 9.81))
    masses = [(float(b["mass"]), np.asarray(traj["body_com"][b["name"]], dtype=float)) for b in model["bodies"]]
    masses.append((float(model["box_mass"]), np.asarray(traj["box_com"], dtype=float)))
    M = sum(m for m, _ in masses)
    acc = sum(m * np.gradient(np.gradient(p, t, axis=0, edge_order=2), t, axis=0, edge_order=2) for m, p in masses)
    R_x, R_y = acc[:, 0], acc[:, 1] + M * g
    tau_ankle = np.asarray(traj["joint_torques_Nm"]["ankle"], dtype=float)
    h = float(model["ankle_height"])
    cop = cop_of(tau_ankle, R_x, R_y, h)
    system_com = sum(m * p[:, 0] for m, p in masses) / M
    return {"cop_x_m": cop, "system_com_x_m": system_com, "vertical_reaction_N": R_y}


def where_words(t_s: np.ndarray, margin: np.ndarray, x_m: np.ndarray, heel: float, toe: float,
                inside: str, outside: str) -> str:
    """When a point is outside heel–toe, in words true of every sample: "throughout" when it is
    outside at all of them, "from t = first" and the time outside when only some, else how close
    it came. `inside` / `outside` name the point's state ("stays on the feet", "is outside the feet")."""
    t_s, margin, x_m = (np.asarray(v, dtype=float) for v in (t_s, margin, x_m))
    k = int(np.argmin(margin))
    nearer = "heel" if (x_m[k] - heel) <= (toe - x_m[k]) else "toe"
    out = margin < 0
    if not out.any():
        return f"{inside}; closest {margin[k] * 100:.1f} cm to the {nearer} at t = {t_s[k]:.2f} s"
    furthest = f"up to {-margin[k] * 100:.1f} cm beyond the {nearer}, at t = {t_s[k]:.2f} s"
    if out.all():
        return f"{outside} throughout ({furthest})"
    first = int(np.argmax(out))
    dt = np.diff(t_s, prepend=t_s[0])
    return f"{outside} from t = {t_s[first]:.2f} s, {float(np.sum(dt[out])):.2f} s in all ({furthest})"


def balance(result: dict[str, Any]) -> dict[str, Any]:
    traj, model = result["trajectory"], result["model"]
    heel, toe = float(model["heel_x"]), float(model["toe_x"])
    t = np.asarray(traj["t"], dtype=float)
    tma = np.asarray(traj["tma"], dtype=float)
    m = margin_m(tma, heel, toe)
    i = int(np.argmin(m))
    nearer = "heel" if (tma[i] - heel) <= (toe - tma[i]) else "toe"
    half_base = (toe - heel) / 2.0
    # the seed's index, not a balance verdict: a body holding a box ahead leans back by design
    verdict = "seed TMA (body without the box) " + where_words(
        t, m, tma, heel, toe, "stays between heel and toe", "is outside heel–toe")
    cp = centre_of_pressure(result)
    cop_m = margin_m(cp["cop_x_m"], heel, toe)
    k = int(np.argmin(cop_m))
    cop_verdict = "the centre of pressure of body and box " + where_words(
        t, cop_m, cp["cop_x_m"], heel, toe, "stays on the feet", "is outside the feet")
    return {
        "margin_m": m.tolist(),
        "min_margin_m": float(m[i]),
        "min_margin_time_s": float(t[i]),
        "nearer_bound": nearer,
        "heel_x": heel,
        "toe_x": toe,
        "max_possible_margin_m": half_base,
        "inside_throughout": bool(np.all(m >= 0)),
        "cop_x_m": cp["cop_x_m"].tolist(),
        "cop_margin_m": cop_m.tolist(),
        "min_cop_margin_m": float(cop_m[k]),
        "min_cop_margin_time_s": float(t[k]),
        "cop_inside_throughout": bool(np.all(cop_m >= 0)),
        "system_com_x_m": cp["system_com_x_m"].tolist(),
        "verdict": verdict,
        "cop_verdict": cop_verdict,
    }
