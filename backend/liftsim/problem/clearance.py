"""Exact clearances of the box and the body, in numpy: what the NLP's smooth clearance rows
(problem/constraints.py `collision_margins`, CasADi) bound from below, evaluated on sampled
motions (a result's, a recording's) without loading CasADi.

One column per CLEARANCES name, feasible when ≥ 0:
- the box against each COLLISION_SEGMENTS axis (seed eqs. (20)–(22)), by the separating-axis
  theorem for two convex sets: the segment is wholly behind the box's near face (the seed's
  criterion, d = X_body − X_edge ≤ 0), wholly above its top, wholly below its bottom, or the
  box's four corners lie wholly on one side of the segment's line. The clearance is the largest
  of those separations: ≥ 0 means separated (a lower bound on the Euclidean distance), < 0 is
  minus the overlap along the best tested axis;
- each SURFACE_ITEMS entry (the box outline, every segment axis) against the start and the end
  surface (problem/surfaces.py; not in the seed): a region {x ≥ edge, bottom ≤ y ≤ top} that
  extends away from the worker, separated by its near edge, its top or its bottom.

Written apart from the CasADi rows (corners projected one by one here, a closed form there),
so a test comparing the two checks both (tests/problem/test_clearance.py).
"""

from __future__ import annotations

import numpy as np

from liftsim.model.body import BODIES, POINTS, seg_param
from liftsim.problem.params import PARAM_INDEX
from liftsim.problem.surfaces import INACTIVE

# Body segments checked against the box (seed eqs. (20)–(22) use the "body line"): the whole
# shank, thigh, trunk and head axes. Arms are excluded: the hands hold the box by its sides.
COLLISION_SEGMENTS: tuple[str, ...] = ("shank", "thigh", "trunk", "head")
# Everything kept out of the start and end surfaces (problem/surfaces.py): the box and every
# body segment (the arms too: over a surface they pass above it, beside the box).
SURFACE_ITEMS: tuple[str, ...] = ("box", "shank", "thigh", "trunk", "head", "upper_arm", "forearm")
# One clearance row per name, feasible when ≥ 0: the box against each body segment, then each
# item against each surface.
CLEARANCES: tuple[str, ...] = COLLISION_SEGMENTS + tuple(f"{item} above the {end} surface"
                                                         for end in ("start", "end") for item in SURFACE_ITEMS)
N_CLEARANCES = len(CLEARANCES)
SURFACE_ENDS: tuple[str, ...] = ("start", "end")


def clearance_rows(ends: tuple[str, ...] = SURFACE_ENDS) -> tuple[int, ...]:
    """Indices into CLEARANCES of the box against the body and of every item against the
    surfaces of `ends` (all of them by default)."""
    return tuple(i for i, name in enumerate(CLEARANCES)
                 if name in COLLISION_SEGMENTS or any(name.endswith(f" the {end} surface") for end in ends))


def obstacle_ends(P: np.ndarray) -> tuple[str, ...]:
    """The ends ("start", "end") whose surface is an obstacle in parameters P: the others carry
    the inactive region (problem/surfaces.py INACTIVE), whose clearance rows never bind."""
    regions = np.asarray(P, dtype=float)[PARAM_INDEX["surfaces"]].reshape(2, 3)
    return tuple(end for end, r in zip(SURFACE_ENDS, regions) if not np.allclose(r, INACTIVE))

# each segment axis from one joint point to the next (the head from the shoulder along the trunk)
_AXES = {"shank": ("ankle", "knee"), "thigh": ("knee", "hip"), "trunk": ("hip", "shoulder"),
         "upper_arm": ("shoulder", "elbow"), "forearm": ("elbow", "wrist")}


def segment_axes(points: np.ndarray, phis: np.ndarray, head_length_m: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """{segment: (a, b)}, each (2, n): the ends of every body segment's axis at n samples, from
    joint points (2, 6, n) in POINTS order and body angles (6, n) in BODIES order (rad). The head
    rides on the trunk: from the shoulder, head_length_m along the trunk's angle."""
    p = {name: points[:, k] for k, name in enumerate(POINTS)}
    out = {seg: (p[a], p[b]) for seg, (a, b) in _AXES.items()}
    trunk = phis[BODIES.index("trunk")]
    out["head"] = (p["shoulder"], p["shoulder"] + head_length_m * np.stack([np.cos(trunk), np.sin(trunk)]))
    return out


def box_segment_clearance(a: np.ndarray, b: np.ndarray, centre: np.ndarray, depth_m: float,
                          height_m: float) -> np.ndarray:
    """(n,) separating-axis clearance of the segment a→b (each (2, n)) from the axis-aligned box
    of centre `centre` (2, n), depth × height."""
    x_near, y_bottom, y_top = centre[0] - depth_m / 2, centre[1] - height_m / 2, centre[1] + height_m / 2
    behind = x_near - np.maximum(a[0], b[0])
    above = np.minimum(a[1], b[1]) - y_top
    below = y_bottom - np.maximum(a[1], b[1])
    along = b - a
    normal = np.stack([-along[1], along[0]]) / np.maximum(np.hypot(along[0], along[1]), 1e-300)
    corners = [centre + np.array([sx * depth_m / 2, sy * height_m / 2])[:, None]
               for sx in (-1.0, 1.0) for sy in (-1.0, 1.0)]
    side = np.stack([np.sum(normal * (c - a), axis=0) for c in corners])  # (4, n) signed distances
    return np.max(np.stack([behind, above, below, side.min(axis=0), -side.max(axis=0)]), axis=0)


def surface_clearance(x_max: np.ndarray, y_min: np.ndarray, y_max: np.ndarray, region) -> np.ndarray:
    """(n,) clearance of an item (x up to x_max, y from y_min to y_max) from a surface region
    (edge_x, top_y, bottom_y) (problem/surfaces.py `Surface.region`)."""
    edge, top, bottom = region
    return np.maximum.reduce([edge - x_max, y_min - top, bottom - y_max])


def clearances(points: np.ndarray, phis: np.ndarray, P: np.ndarray) -> np.ndarray:
    """(n, N_CLEARANCES) exact clearances (CLEARANCES columns) at n samples: `points` (2, 6, n)
    joint positions, `phis` (n, 6) body angles (rad), as `result.evaluate` gives them, and the
    task's parameter vector P (problem/params.py: box, grip, surfaces, body)."""
    P = np.asarray(P, dtype=float).ravel()
    points, phis = np.asarray(points, dtype=float), np.asarray(phis, dtype=float).T
    _, depth, height = P[PARAM_INDEX["box"]]
    centre = points[:, POINTS.index("wrist")] + P[PARAM_INDEX["grip"]][:, None]
    axes = segment_axes(points, phis, float(seg_param(P[PARAM_INDEX["body"]], "head", "length")))
    cols = [box_segment_clearance(*axes[seg], centre, depth, height) for seg in COLLISION_SEGMENTS]
    extents = {"box": (centre[0] + depth / 2, centre[1] - height / 2, centre[1] + height / 2)}
    for item in SURFACE_ITEMS[1:]:
        a, b = axes[item]
        extents[item] = (np.maximum(a[0], b[0]), np.minimum(a[1], b[1]), np.maximum(a[1], b[1]))
    surfaces = P[PARAM_INDEX["surfaces"]]
    for k in range(2):  # start, then end
        cols += [surface_clearance(*extents[item], surfaces[3 * k: 3 * k + 3]) for item in SURFACE_ITEMS]
    return np.stack(cols, axis=1)
