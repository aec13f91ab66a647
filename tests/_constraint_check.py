"""Independent re-evaluation of a result's constraints, from the result JSON alone.

`check_result_constraints(result) -> list[str]` returns human-readable violations (empty = the
result satisfies its own constraints). Nothing here calls the solver, the transcription or the
CasADi model: kinematics and inverse dynamics are recomputed in numpy with the independent
Newton–Euler code (liftsim.model.newton_euler) from `model.bodies` and the joint angles.

Checked at the optimisation's own time sequences (`nodes`), seed §3.2:
- wrist start/end (seed eq. 18): wrist(q(0)) = start, wrist(q(T)) = end, |Δ| ≤ TOL_POS_M;
- elevating (seed eq. 17, relaxed above the destination as docs/engine.md, "Surfaces", says):
  y_wrist(t_j) ≥ min(y_wrist(t_{j−1}), y_end) − TOL_POS_M;
- ranges of motion and torque limits (seed eq. 13), within the solver's bound tolerance;
- collision (seed eqs. 20–22): the shank, thigh and trunk *line segments* (the whole segment,
  not a few points on it) do not enter the box rectangle (centre at the wrist plus
  `model.box_grip_m`, depth × height),
  penetration ≤ TOL_COLLISION_M; the box bottom stays above the floor;
- inverse dynamics (seed eq. 19): nodes hold angles and torques only, so q̇ and q̈ come from
  the dense trajectory by central finite differences (step h = the sample spacing); the
  Newton–Euler torques at the dense samples must match `trajectory.joint_torques_Nm` within
  the finite-difference error estimate |τ(h) − τ(2h)| (Richardson: the O(h²) error of τ(h) is
  about a third of that) plus half the torque's second difference |τ(t+2h) − 2τ(t) + τ(t−2h)|
  (the error scale at the kinks of τ(t) at spline knots, where Richardson fails) plus TOL_TAU_NM; and the node torques must equal the dense torques at
  the node times (interpolated; tolerance = the interpolation error estimate + TOL_TAU_NM).
Also consistency of the dense arrays: trajectory.points = kinematics(trajectory angles).
"""

from __future__ import annotations

import numpy as np

from liftsim.model.newton_euler import inverse_dynamics_ne, link_kinematics

JOINTS = ("ankle", "knee", "hip", "shoulder", "elbow")
BODIES = ("shank", "thigh", "trunk", "head", "upper_arm", "forearm")
POINTS = ("ankle", "knee", "hip", "shoulder", "elbow", "wrist")
TOL_POS_M = 1e-5  # Ipopt constr_viol_tol 1e-8 on the wrist residual, with margin
TOL_ANGLE_DEG = 1e-4
TOL_TAU_REL = 1e-5  # bound relaxation of Ipopt (1e-8 relative) with margin
TOL_COLLISION_M = 1e-4
TOL_TAU_NM = 0.5  # floor of the inverse-dynamics comparison, N·m (round-off of FD in time)


def body_vector(result: dict) -> np.ndarray:
    """`model.bodies` as the body_param_vector layout (length, mass, com, inertia; gravity)."""
    bodies = {b["name"]: b for b in result["model"]["bodies"]}
    v = []
    for name in BODIES:
        b = bodies[name]
        v += [b["length"], b["mass"], b["com"], b["inertia"]]
    v.append(result["model"]["gravity"])
    return np.asarray(v, dtype=float)


def _angles_rad(block: dict) -> np.ndarray:
    return np.radians(np.column_stack([np.asarray(block[j], dtype=float) for j in JOINTS]))


def _torques(block: dict) -> np.ndarray:
    return np.column_stack([np.asarray(block[j], dtype=float) for j in JOINTS])


def _segment_penetration(a, b, box) -> float:
    """Max over the segment a→b of the depth inside the rectangle box = (x0, x1, y0, y1):
    depth(p) = min(x − x0, x1 − x, y − y0, y1 − y) is concave, so sample it densely."""
    s = np.linspace(0.0, 1.0, 201)[:, None]
    p = a[None, :] + s * (b - a)[None, :]
    x0, x1, y0, y1 = box
    depth = np.minimum.reduce([p[:, 0] - x0, x1 - p[:, 0], p[:, 1] - y0, y1 - p[:, 1]])
    return float(depth.max())


def _grip(model: dict) -> np.ndarray:
    g = model.get("box_grip_m") or {"x": 0.0, "y": 0.0}
    return np.array([float(g["x"]), float(g["y"])])


def _fd_torques(t, q, p, m_box, step: int, ks, grip=(0.0, 0.0)):
    """Newton–Euler torques at samples ks with central differences of spacing step·h."""
    h = (t[-1] - t[0]) / (len(t) - 1) * step
    qd = (q[ks + step] - q[ks - step]) / (2 * h)
    qdd = (q[ks + step] - 2 * q[ks] + q[ks - step]) / h**2
    return np.array([inverse_dynamics_ne(q[k], qd[i], qdd[i], p, m_box, grip) for i, k in enumerate(ks)])


def check_result_constraints(result: dict) -> list[str]:
    out: list[str] = []
    task, model, nodes, traj = result["task"], result["model"], result["nodes"], result["trajectory"]
    p = body_vector(result)
    m_box = float(model["box_mass"])
    depth, height = float(task["box"]["depth"]), float(task["box"]["height"])
    T = float(task["duration"])
    t_n = np.asarray(nodes["t"], dtype=float)
    q_n = _angles_rad(nodes["joint_angles_deg"])
    tau_n = _torques(nodes["joint_torques_Nm"])
    kin_n = [link_kinematics(q, np.zeros(5), np.zeros(5), p) for q in q_n]
    wrist_n = np.array([k["joint_pos"][5] for k in kin_n])

    if abs(t_n[0]) > 1e-9 or abs(t_n[-1] - T) > 1e-9:
        out.append(f"nodes.t must span [0, T={T}], got [{t_n[0]}, {t_n[-1]}]")
    for i, field in ((0, "start"), (-1, "end")):
        target = np.array([task[field]["x"], task[field]["y"]], dtype=float)
        err = float(np.max(np.abs(wrist_n[i] - target)))
        if err > TOL_POS_M:
            out.append(f"wrist {field}: {wrist_n[i].round(6).tolist()} vs target {target.tolist()} (|Δ|={err:.2e} m)")
    y_end = float(task["end"]["y"])
    dy = wrist_n[1:, 1] - np.minimum(wrist_n[:-1, 1], y_end)
    for j in np.flatnonzero(dy < -TOL_POS_M - 1e-3 / 2):  # 0.5 mm: the smooth min of the NLP's row
        out.append(f"elevating: wrist drops {-dy[j]:.2e} m between nodes {j} and {j + 1}")
    grip = _grip(model)

    for i, joint in enumerate(JOINTS):
        lo, hi = model["joint_ranges_deg"][joint]
        qd_deg = np.degrees(q_n[:, i])
        for j in np.flatnonzero((qd_deg < lo - TOL_ANGLE_DEG) | (qd_deg > hi + TOL_ANGLE_DEG)):
            out.append(f"range of motion: {joint} = {qd_deg[j]:.4f}° at node {j}, outside [{lo}, {hi}]")
        lo, hi = model["joint_torque_limits_Nm"][joint]
        tol = TOL_TAU_REL * max(1.0, abs(lo), abs(hi))
        for j in np.flatnonzero((tau_n[:, i] < lo - tol) | (tau_n[:, i] > hi + tol)):
            out.append(f"torque limit: {joint} = {tau_n[j, i]:.4f} N·m at node {j}, outside [{lo}, {hi}]")

    floor_y = -float(model["ankle_height"])
    head_len = p[4 * BODIES.index("head")]
    for j, k in enumerate(kin_n):
        w = wrist_n[j] + grip
        box = (w[0] - depth / 2, w[0] + depth / 2, w[1] - height / 2, w[1] + height / 2)
        if box[2] < floor_y - TOL_POS_M:
            out.append(f"box below the floor at node {j}: bottom y = {box[2]:.4f} m < {floor_y:.4f} m")
        jp = k["joint_pos"]
        head_top = jp[3] + head_len * np.array([np.cos(k["phi"][2]), np.sin(k["phi"][2])])
        for name, a, b in (("shank", jp[0], jp[1]), ("thigh", jp[1], jp[2]), ("trunk", jp[2], jp[3]),
                           ("head", jp[3], head_top)):
            pen = _segment_penetration(a, b, box)
            if pen > TOL_COLLISION_M:
                out.append(f"collision: {name} enters the box by {pen * 1000:.1f} mm at node {j} (t={t_n[j]:.3f} s)")

    # dense trajectory: points consistent with angles, then inverse dynamics by Newton–Euler
    t = np.asarray(traj["t"], dtype=float)
    q = _angles_rad(traj["joint_angles_deg"])
    tau = _torques(traj["joint_torques_Nm"])
    pts = {name: np.asarray(traj["points"][name], dtype=float) for name in POINTS}
    worst = 0.0
    for k in range(0, len(t), max(1, len(t) // 25)):
        jp = link_kinematics(q[k], np.zeros(5), np.zeros(5), p)["joint_pos"]
        worst = max(worst, max(float(np.max(np.abs(jp[i] - pts[n][k]))) for i, n in enumerate(POINTS)))
    if worst > 1e-6:
        out.append(f"trajectory.points differ from the kinematics of trajectory.joint_angles_deg by {worst:.2e} m")

    ks = np.arange(2, len(t) - 2)  # interior samples where both stencils fit
    tau_h = _fd_torques(t, q, p, m_box, 1, ks, grip)
    tau_2h = _fd_torques(t, q, p, m_box, 2, ks, grip)
    curvature = np.abs(tau[ks + 2] - 2 * tau[ks] + tau[ks - 2])  # FD error scale at kinks of τ(t)
    allowed = np.abs(tau_h - tau_2h) + 0.5 * curvature + TOL_TAU_NM
    bad = np.abs(tau[ks] - tau_h) > allowed
    for i, j in zip(*np.nonzero(bad)):
        out.append(f"inverse dynamics: {JOINTS[j]} torque {tau[ks[i], j]:.2f} N·m at t={t[ks[i]]:.3f} s, "
                   f"Newton–Euler gives {tau_h[i, j]:.2f} (allowed ±{allowed[i, j]:.2f})")
        if len(out) > 40:
            break

    for j in range(5):
        lin = np.interp(t_n, t, tau[:, j])
        cub = _cubic_interp(t, tau[:, j], t_n)
        allowed = np.abs(cub - lin) + TOL_TAU_NM
        for n in np.flatnonzero(np.abs(tau_n[:, j] - cub) > allowed):
            out.append(f"inverse dynamics at node {n}: {JOINTS[j]} node torque {tau_n[n, j]:.2f} N·m vs "
                       f"dense trajectory {cub[n]:.2f} N·m (allowed ±{allowed[n]:.2f})")
        q_cub = _cubic_interp(t, q[:, j], t_n)
        if np.max(np.abs(np.degrees(q_cub - q_n[:, j]))) > 1e-2:
            out.append(f"nodes.joint_angles_deg[{JOINTS[j]}] disagree with the dense trajectory at the node times")
    return out


def _cubic_interp(t, y, t_new):
    from scipy.interpolate import CubicSpline

    return CubicSpline(t, y)(t_new)


# Limits on the whole dense trajectory (not only the nodes): what a default result promises.
DENSE_PENETRATION_TOL_M = 0.002
DENSE_TORQUE_TOL_REL = 1e-6


def check_dense_limits(result: dict, penetration_tol_m: float = DENSE_PENETRATION_TOL_M) -> list[str]:
    """Violations of the torque limits, the ranges of motion, the body–box collision and the
    surfaces at every sample of `trajectory`, from the result JSON alone: torques as reported
    (which check_result_constraints holds to Newton–Euler), angles, the shank, thigh, trunk and
    head line segments (Newton–Euler kinematics of the angles) against the box rectangle
    `trajectory.box_corners`, and the box and every segment against the start and end surfaces."""
    out: list[str] = []
    model, traj = result["model"], result["trajectory"]
    t = np.asarray(traj["t"], dtype=float)
    q_deg = np.column_stack([np.asarray(traj["joint_angles_deg"][j], dtype=float) for j in JOINTS])
    tau = _torques(traj["joint_torques_Nm"])
    for i, j in enumerate(JOINTS):
        lo, hi = model["joint_torque_limits_Nm"][j]
        tol = DENSE_TORQUE_TOL_REL * max(abs(lo), abs(hi))
        bad = np.flatnonzero((tau[:, i] < lo - tol) | (tau[:, i] > hi + tol))
        if bad.size:
            k = bad[np.argmax(np.maximum(lo - tau[bad, i], tau[bad, i] - hi))]
            out.append(f"torque: {j} = {tau[k, i]:.1f} N·m at t = {t[k]:.3f} s, outside [{lo:.1f}, {hi:.1f}]")
        lo, hi = model["joint_ranges_deg"][j]
        bad = np.flatnonzero((q_deg[:, i] < lo - TOL_ANGLE_DEG) | (q_deg[:, i] > hi + TOL_ANGLE_DEG))
        if bad.size:
            k = bad[np.argmax(np.maximum(lo - q_deg[bad, i], q_deg[bad, i] - hi))]
            out.append(f"range: {j} = {q_deg[k, i]:.3f}° at t = {t[k]:.3f} s, outside [{lo}, {hi}]")
    p = body_vector(result)
    head_len = p[4 * BODIES.index("head")]
    q = np.radians(q_deg)
    worst = (0.0, None, None)
    for k in range(len(t)):
        c = np.asarray(traj["box_corners"][k], dtype=float)
        box = (c[:, 0].min(), c[:, 0].max(), c[:, 1].min(), c[:, 1].max())
        kk = link_kinematics(q[k], np.zeros(5), np.zeros(5), p)
        jp = kk["joint_pos"]
        head_top = jp[3] + head_len * np.array([np.cos(kk["phi"][2]), np.sin(kk["phi"][2])])
        for name, a, b in (("shank", jp[0], jp[1]), ("thigh", jp[1], jp[2]), ("trunk", jp[2], jp[3]),
                           ("head", jp[3], head_top)):
            pen = _segment_penetration(a, b, box)
            if pen > worst[0]:
                worst = (pen, name, t[k])
    if worst[0] > penetration_tol_m:
        out.append(f"collision: {worst[1]} enters the box by {worst[0] * 1000:.1f} mm at t = {worst[2]:.3f} s")
    return out + _surface_breaches(result, penetration_tol_m)


def _surface_breaches(result: dict, tol_m: float) -> list[str]:
    """The box (`trajectory.box_corners`) and every body segment (points along the lines
    between `trajectory.points`, the head from the shoulder along the trunk) against each
    obstacle the task's surfaces are (liftsim.problem.surfaces: their regions only, derived
    from the stored task; no solver): depth inside {x ≥ edge, bottom ≤ y ≤ top} beyond tol_m."""
    from liftsim.problem.surfaces import task_surfaces
    from liftsim.problem.task import parse_task

    traj = result["trajectory"]
    pts = {k: np.asarray(v, dtype=float) for k, v in traj["points"].items()}
    head_len = next(b["length"] for b in result["model"]["bodies"] if b["name"] == "head")
    phi = np.radians(np.asarray(traj["body_angle_deg"]["trunk"], dtype=float))
    pts["head_top"] = pts["shoulder"] + head_len * np.column_stack([np.cos(phi), np.sin(phi)])
    lam = np.linspace(0.0, 1.0, 21)[None, :, None]
    items = {name: pts[a][:, None, :] + lam * (pts[b] - pts[a])[:, None, :]  # (n, 21, 2) along each segment
             for name, (a, b) in {"shank": ("ankle", "knee"), "thigh": ("knee", "hip"), "trunk": ("hip", "shoulder"),
                                  "head": ("shoulder", "head_top"), "upper_arm": ("shoulder", "elbow"),
                                  "forearm": ("elbow", "wrist")}.items()}
    corners = np.asarray(traj["box_corners"], dtype=float)  # (n, 4, 2)
    t = np.asarray(traj["t"], dtype=float)
    out = []
    for end, s in task_surfaces(parse_task(result["task"]), result["model"]["ankle_height"]).items():
        if not s.obstacle:
            continue
        # the box: its rectangle's overlap with the region, the smallest of the three depths
        box = np.minimum.reduce([corners[:, :, 0].max(1) - s.edge_x, s.top_y - corners[:, :, 1].min(1),
                                 corners[:, :, 1].max(1) - s.bottom_y])
        depths = {"box": box}
        for name, p in items.items():  # a point's depth inside the region; the segment's deepest point
            depths[name] = np.minimum.reduce([p[..., 0] - s.edge_x, s.top_y - p[..., 1], p[..., 1] - s.bottom_y]).max(1)
        for name, d in depths.items():
            k = int(np.argmax(d))
            if d[k] > tol_m:
                out.append(f"surface: the {name} enters the {end} {s.kind} by {d[k] * 1000:.1f} mm at t = {t[k]:.3f} s")
    return out
