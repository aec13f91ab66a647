"""The default prediction moves as people lift: two lifts, each checked point by point.

1. The seed lift (seed §4, Table 2): a table below a shelf.
2. A floor-to-bench lift whose bench starts beyond the floor box: a 12 kg box, 30 × 30 cm, the
   hands 15 cm above the floor and 35 cm out, to 100 cm high and 65 cm out, in 1.5 s, by a
   1.60 m, 55 kg worker.

Points (docs/engine.md, "The seed lift's prediction", the floor-to-bench lift): no straight-legged stoop pinned at the
hip limit at lift-off; at placement the knee ≤ 30° and the hip ≤ 70°; on the way up the knee
never bends again by more than 10°; by half time the knee has made at least half of its
extension; neither the box nor a body segment passes below a surface's top beyond its edge
(the exact clearances of problem/surfaces.py on every sample, 5 mm of tolerance for the
smoothing of the NLP's rows).
"""

import numpy as np
import pytest

from liftsim.model.subjects import body_for_subject
from liftsim.problem import constraints as con
from liftsim.problem.resolved import resolve
from liftsim.problem.task import SEED_TASK
from liftsim.result import evaluate_task
from liftsim.solve import solve_task

SUBJECT = {"stature_m": 1.60, "mass_kg": 55.0}
_AH = body_for_subject(SUBJECT).ankle_height
FLOOR_TO_BENCH = {"name": "floor to bench", "box": {"depth": 0.30, "height": 0.30, "mass": 12.0},
                  "start": {"x": 0.35, "y": round(0.15 - _AH, 6)}, "end": {"x": 0.65, "y": round(1.00 - _AH, 6)},
                  "duration": 1.5, "subject": SUBJECT}
LIFTS = {"seed lift": SEED_TASK, "floor to bench": FLOOR_TO_BENCH}

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module", params=list(LIFTS))
def lift(request):
    return request.param, solve_task(LIFTS[request.param])


def _knee_hip(result):
    a = result["trajectory"]["joint_angles_deg"]
    return np.asarray(a["knee"]), np.asarray(a["hip"])


def test_no_straight_legged_stoop_pinned_at_the_hip_limit(lift):
    name, r = lift
    knee, hip = _knee_hip(r)
    hip_max = r["model"]["joint_ranges_deg"]["hip"][1]
    assert knee[0] >= 20.0, f"{name}: lift-off knee {knee[0]:.0f}° is straight-legged"
    assert hip[0] <= hip_max - 5.0, f"{name}: lift-off hip {hip[0]:.0f}° pinned at its limit {hip_max:.0f}°"


def test_upright_at_placement(lift):
    name, r = lift
    knee, hip = _knee_hip(r)
    assert knee[-1] <= 30.0 and hip[-1] <= 70.0, f"{name}: placement knee {knee[-1]:.0f}°, hip {hip[-1]:.0f}°"


def test_knees_never_bend_again_by_more_than_10_degrees(lift):
    name, r = lift
    knee, _ = _knee_hip(r)
    rebend = float(np.max(knee - np.minimum.accumulate(knee)))
    assert rebend <= 10.0, f"{name}: the knee bends again by {rebend:.1f}°"


def test_half_the_knee_extension_by_half_time(lift):
    name, r = lift
    knee, _ = _knee_hip(r)
    t = np.asarray(r["trajectory"]["t"])
    mid = int(np.searchsorted(t, t[-1] / 2))
    total = knee[0] - knee[-1]
    assert total > 0, f"{name}: the knee does not extend ({knee[0]:.0f}° → {knee[-1]:.0f}°)"
    assert knee[0] - knee[mid] >= 0.5 * total, f"{name}: {100 * (knee[0] - knee[mid]) / total:.0f} % by half time"


def test_nothing_passes_below_a_surface_beyond_its_edge(lift):
    name, r = lift
    rt = resolve(r["task"])
    tr = r["trajectory"]
    # the result's own samples, re-evaluated (121 samples of the trajectory)
    q = np.radians(np.column_stack([tr["joint_angles_deg"][j] for j in con.JOINTS]))
    ev = evaluate_task(rt, q, q * 0, q * 0)
    m = con.collision_margins_exact_batch(ev["points"], ev["phi"], rt.P)
    nb = len(con.COLLISION_SEGMENTS)
    worst = m[:, nb:].min()
    k, j = np.unravel_index(int(np.argmin(m[:, nb:])), m[:, nb:].shape)
    assert worst >= -0.005, f"{name}: {con.CLEARANCES[nb + j]} breached by {-100 * worst:.1f} cm at t = {tr['t'][k]:.2f} s"


def test_the_centre_of_pressure_stays_on_the_feet(lift):
    """A person who lifts this way stays standing: the centre of pressure of body and box stays
    between heel and toe on every sample (analysis.balance; the default's `balance` "feet")."""
    name, r = lift
    b = r["analysis"]["balance"]
    assert b["cop_inside_throughout"], f"{name}: {b['cop_verdict']}"
