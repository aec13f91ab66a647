"""The report's figures and workplace text: posture strip, a still of the 3D scene (an SVG side
view of the same geometry `liftsim.scene` records), the task in workplace terms, and the
paragraph of model assumptions and departures from the seed."""

from __future__ import annotations

import math
from html import escape
from typing import Any

import numpy as np

from liftsim.analysis.niosh import hand_position_cm
from liftsim.export.words import method_words, objective_words, subject_words
from liftsim.scene.describe import HEAD_RADIUS_M, RADII_M, body_scale
from liftsim.scene.geometry import surfaces, torque_share_color, torque_shares

CHAIN = ("ankle", "knee", "hip", "shoulder", "elbow", "wrist")
ORDER = ("shank", "thigh", "trunk", "head", "upper_arm", "forearm")  # far to near in the side view


def _rgb(c) -> str:
    return f"rgb({c[0]},{c[1]},{c[2]})"


def _frame(result: dict[str, Any]):
    """World window (x, z above the floor) of the whole motion and the transform to SVG units."""
    traj, model = result["trajectory"], result["model"]
    ah = float(model.get("ankle_height", 0.0))
    pts = np.vstack([np.asarray(v, dtype=float) for v in traj["points"].values()] +
                    ([np.asarray(traj["box_corners"], dtype=float).reshape(-1, 2)] if traj.get("box_corners") else []))
    x0 = min(pts[:, 0].min(), float(model["heel_x"])) - 0.15
    x1 = max(pts[:, 0].max(), float(model["toe_x"])) + 0.15
    z1 = pts[:, 1].max() + ah + 0.25
    return ah, x0, x1, -0.05, z1


def posture_strip_svg(result: dict[str, Any], n: int = 8, height_px: int = 110) -> str:
    """n stick figures at equal steps of t (seed Fig. 6), box at the wrist, floor and heel–toe."""
    traj, model = result["trajectory"], result["model"]
    t = traj["t"]
    idx = [round(k * (len(t) - 1) / (n - 1)) for k in range(n)]
    ah, x0, x1, z0, z1 = _frame(result)
    s = height_px / (z1 - z0)
    cell = (x1 - x0) * s
    box = result["task"]["box"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {cell * n:.0f} {height_px + 14}" role="img" '
           f'aria-label="Postures over the lift" font-family="sans-serif" font-size="9" class="strip">']
    for k, i in enumerate(idx):
        ox = k * cell

        def P(x, z):
            return f"{ox + (x - x0) * s:.1f},{height_px - (z - z0) * s:.1f}"
        out.append(f'<line x1="{ox + 2}" x2="{ox + cell - 2:.1f}" y1="{height_px - (0 - z0) * s:.1f}" y2="{height_px - (0 - z0) * s:.1f}" stroke="#999"/>')
        out.append(f'<polyline points="{P(float(model["heel_x"]), 0)} {P(float(model["toe_x"]), 0)}" stroke="#1e9a5a" stroke-width="3"/>')
        (bx, by) = traj["box_com"][i]
        bz = by + ah
        out.append(f'<rect x="{ox + (bx - box["depth"] / 2 - x0) * s:.1f}" y="{height_px - (bz + box["height"] / 2 - z0) * s:.1f}" '
                   f'width="{box["depth"] * s:.1f}" height="{box["height"] * s:.1f}" fill="rgba(190,140,70,0.35)" stroke="#9a6a2a"/>')
        chain = " ".join(P(traj["points"][p][i][0], traj["points"][p][i][1] + ah) for p in CHAIN if p in traj["points"])
        out.append(f'<polyline points="{chain}" fill="none" stroke="#345" stroke-width="2" stroke-linejoin="round"/>')
        out.append(f'<text x="{ox + cell / 2:.1f}" y="{height_px + 11}" text-anchor="middle">{t[i]:.2f} s</text>')
    out.append("</svg>")
    return "".join(out)


def scene_still_svg(result: dict[str, Any], width_px: int = 260, height_px: int = 230) -> tuple[str, float]:
    """The 3D scene from its side camera as an SVG still, at the instant of the highest joint
    torque share: floor, surfaces, feet, capsules (drawn as round-capped strokes of the scene's
    radii), joints coloured by torque share with the legend, box, wrist trail and the COM on the
    floor. Returns (svg, t of the still)."""
    traj, model = result["trajectory"], result["model"]
    shares = torque_shares(result)
    peak = np.max(np.vstack(list(shares.values())), axis=0) if shares else np.zeros(len(traj["t"]))
    i = int(np.argmax(peak))
    ah, x0, x1, z0, z1 = _frame(result)
    s = min(width_px / (x1 - x0), (height_px - 18) / (z1 - z0))

    def X(x):
        return (x - x0) * s

    def Z(z):
        return height_px - 18 - (z - z0) * s
    box = result["task"]["box"]
    k = body_scale(model)
    pts = {p: np.asarray(traj["points"][p][i], dtype=float) + [0.0, ah] for p in traj["points"]}
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width_px} {height_px}" role="img" '
           f'aria-label="3D scene, side view" font-family="sans-serif" font-size="9" class="still">',
           f'<rect x="0" y="{Z(0):.1f}" width="{width_px}" height="{height_px - 18 - Z(0) + 1:.1f}" fill="#e4e4e4"/>',
           f'<line x1="{X(model["heel_x"]):.1f}" x2="{X(model["toe_x"]):.1f}" y1="{Z(0.005):.1f}" y2="{Z(0.005):.1f}" stroke="#1e9a5a" stroke-width="3"/>']
    for end, sf in surfaces(result).items():
        if sf["kind"] == "floor":
            continue
        out.append(f'<rect x="{X(sf["x_m"] - sf["depth_m"] / 2):.1f}" y="{Z(sf["height_m"]):.1f}" width="{sf["depth_m"] * s:.1f}" '
                   f'height="{0.03 * s:.1f}" fill="#96785f"/>')
        out.append(f'<line x1="{X(sf["x_m"] + sf["depth_m"] / 2 - 0.02):.1f}" x2="{X(sf["x_m"] + sf["depth_m"] / 2 - 0.02):.1f}" '
                   f'y1="{Z(sf["height_m"]):.1f}" y2="{Z(0):.1f}" stroke="#96785f" stroke-width="2"/>')
        out.append(f'<text x="{X(sf["x_m"] + sf["depth_m"] / 2) + 3:.1f}" y="{Z(sf["height_m"]) + 3:.1f}" fill="#555">'
                   f'{sf["kind"]} {100 * sf["height_m"]:.0f} cm</text>')
    wrist = np.asarray(traj["points"]["wrist"], dtype=float)
    out.append('<polyline points="' + " ".join(f"{X(x):.1f},{Z(y + ah):.1f}" for x, y in wrist) +
               '" fill="none" stroke="rgb(200,40,160)" stroke-width="1.2"/>')
    out.append(f'<rect x="{X(model["heel_x"]):.1f}" y="{Z(ah):.1f}" width="{(model["toe_x"] - model["heel_x"]) * s:.1f}" '
               f'height="{ah * s:.1f}" fill="rgb(50,55,70)"/>')
    base = {"shank": "ankle", "thigh": "knee", "trunk": "hip", "head": "shoulder", "upper_arm": "shoulder", "forearm": "elbow"}
    for name in ORDER:
        body = next((b for b in model["bodies"] if b["name"] == name), None)
        if body is None or base[name] not in pts:
            continue
        phi = math.radians(float(traj["body_angle_deg"][name][i]))
        a = pts[base[name]]
        b = a + float(body["length"]) * np.array([math.cos(phi), math.sin(phi)])
        r = RADII_M.get(name, (0.04, 0.04))[1] * k
        color = "rgb(220,180,150)" if name == "head" else "rgb(70,110,180)"
        out.append(f'<line x1="{X(a[0]):.1f}" y1="{Z(a[1]):.1f}" x2="{X(b[0]):.1f}" y2="{Z(b[1]):.1f}" stroke="{color}" '
                   f'stroke-width="{2 * r * s:.1f}" stroke-linecap="round"/>')
        if name == "head":
            out.append(f'<circle cx="{X(b[0]):.1f}" cy="{Z(b[1]):.1f}" r="{HEAD_RADIUS_M * k * s:.1f}" fill="{color}"/>')
    bx, by = traj["box_com"][i]
    out.append(f'<rect x="{X(bx - box["depth"] / 2):.1f}" y="{Z(by + ah + box["height"] / 2):.1f}" width="{box["depth"] * s:.1f}" '
               f'height="{box["height"] * s:.1f}" fill="rgb(190,140,70)" stroke="#7a5020"/>')
    for p, xz in pts.items():
        c = torque_share_color(shares[p][i]) if p in shares else (40, 40, 40)
        out.append(f'<circle cx="{X(xz[0]):.1f}" cy="{Z(xz[1]):.1f}" r="{0.05 * k * s:.1f}" fill="{_rgb(c)}" stroke="#222" stroke-width="0.5">'
                   f'<title>{escape(p)}{"" if p not in shares else f": {100 * shares[p][i]:.0f} % of limit"}</title></circle>')
    com = traj.get("com")
    if com:
        out.append(f'<ellipse cx="{X(com[i][0]):.1f}" cy="{Z(0):.1f}" rx="{0.03 * s:.1f}" ry="2" fill="rgb(220,50,50)"/>')
    for j in range(11):
        out.append(f'<rect x="{4 + j * 9}" y="{height_px - 12}" width="9" height="7" fill="{_rgb(torque_share_color(j / 10))}"/>')
    out.append(f'<text x="{4 + 11 * 9 + 4}" y="{height_px - 5}">joint torque 0–100 % of limit · t = {traj["t"][i]:.2f} s</text>')
    out.append("</svg>")
    return "".join(out), float(traj["t"][i])


def workplace_rows(result: dict[str, Any]) -> list[tuple[str, str]]:
    """The task as an ergonomist measures it: hands (NIOSH H, V), surfaces, box, subject."""
    task, model = result.get("task") or {}, result["model"]
    ah = float(model.get("ankle_height", 0.0))
    box = task.get("box", {})
    surf = surfaces(result)

    def hands(end: str) -> str:
        H, V = hand_position_cm((task[end]["x"], task[end]["y"]), ah)
        sf = surf["start" if end == "start" else "end"]
        on = "the floor" if sf["kind"] == "floor" else f"a {sf['kind']} at {100 * sf['height_m']:.0f} cm"
        return f"H {H:.0f} cm, V {V:.0f} cm (box on {on})"
    subject = task.get("subject") or "default"
    if isinstance(subject, dict) and "stature_m" in subject:
        who = subject_words(subject)
    elif subject == "seed":
        who = f"seed Table 3 body ({model.get('total_mass', sum(b['mass'] for b in model['bodies'])):.1f} kg as printed)"
    else:
        who = "explicit segment table"
    erg = task.get("ergonomics") or {}
    return [
        ("Start (hands)", hands("start")),
        ("End (hands)", hands("end")),
        ("Box", f"{100 * box.get('depth', 0):.0f} × {100 * box.get('height', 0):.0f} cm, {box.get('mass')} kg"),
        ("Duration", f"{task.get('duration')} s"),
        ("Worker", who),
        ("Frequency, duration", f"{erg.get('frequency_per_min', 0.2)} lifts/min for ≤ {erg.get('work_duration_h', 1)} h; "
                                f"coupling {erg.get('coupling', 'good')}, asymmetry {erg.get('asymmetry_deg', 0)}°"),
    ]


def assumptions_paragraph(result: dict[str, Any]) -> str:
    model, task = result["model"], result.get("task") or {}
    mass = float(model.get("total_mass", sum(b["mass"] for b in model["bodies"])))
    obj = task.get("objective", "ankle_torque")
    seed_body = task.get("subject") == "seed"
    body = ("the seed's Table 3 as printed, heavier than the seed's 65 kg subjects" if seed_body
            else "the chosen subject scaled from stature and mass, feet excluded")
    grip = task.get("grip") or {}
    gx, gy = (100 * float(grip.get(k, 0.0)) for k in ("x", "y"))
    box_at = ("its centre at the wrist" if abs(gx) < 0.05 and abs(gy) < 0.05
              else f"its centre {abs(gx):.0f} cm {'ahead of' if gx >= 0 else 'behind'} and "
                   f"{abs(gy):.0f} cm {'above' if gy >= 0 else 'below'} the wrist")
    balance = ("the centre of pressure held on the feet; " if task.get("balance") == "feet" else "")
    return (
        "Model and assumptions. A planar (side-view) 5-joint body (ankle, knee, hip, shoulder, elbow) with "
        "both legs and both arms lumped into one chain, the head rigid on the trunk, the feet fixed flat on the floor "
        "and no lumbar joint: the trunk is one rigid segment, on which L5/S1 is placed from published segment data "
        f"and loaded top-down by Newton–Euler. The body is {mass:.1f} kg ({escape(body)}). "
        "The motion is predicted by optimisation, not measured "
        f"(objective: {escape(objective_words(obj))}; solved by {escape(method_words(task))}): "
        "one plausible lift, not the worker's own. H and V are read from the predicted wrist path, from the ankle joint "
        "and the floor. Departures from the seed: anatomical joint angles; the box's inertial force added to its weight, "
        f"{box_at}; {balance}heel–toe bounds, ranges of motion and joint torque limits (Robert et al. 2013, both "
        "limbs) scaled with body weight × height; whole-segment box collision; small extra objective terms that make "
        "the answer unique; NIOSH, low-back and balance analyses added (docs/overview.md, \u201cWhere LiftSim departs "
        "from the seed\u201d)."
    )
