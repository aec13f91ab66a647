"""limit_checks "adaptive" (the default): limits held on every dense sample by constraint
generation (liftsim.refine), checked from the result JSON by an independent re-evaluation
(tests/_constraint_check.check_dense_limits: Newton–Euler kinematics, whole segments)."""

import copy

import numpy as np
import pytest
from _constraint_check import check_dense_limits, check_result_constraints

from liftsim.problem.errors import SolveFailed
from liftsim.problem.task import SEED_PRESET_TASK, SEED_TASK
from liftsim.solve import solve_task

# Where node-only checks break a limit between the sequences and "adaptive" holds it
# (docs/transcriptions.md, "Limits between the time sequences"; bench/limits_between.py writes
# what each mode gives on these two). Torque: the seed lift, default settings, with the heaviest
# box at which "adaptive" holds every limit and a torque is the only limit node-only checks break.
# Collision: the seed preset with a 25 kg box enters the shank between the sequences.
HEAVY = dict(copy.deepcopy(SEED_TASK), box={**SEED_TASK["box"], "mass": 32.0})
COLLIDING = dict(copy.deepcopy(SEED_PRESET_TASK), box={**SEED_TASK["box"], "mass": 25.0})


def _checks(task: dict, checks: str) -> dict:
    return dict(copy.deepcopy(task), transcription={"kind": "paper", "limit_checks": checks})


@pytest.mark.slow
@pytest.mark.parametrize("task, broken", [(HEAVY, "torque"), (COLLIDING, "collision")], ids=["torque", "collision"])
def test_adaptive_holds_where_node_only_checks_break(task, broken):
    nodes = solve_task(_checks(task, "nodes"))
    adaptive = solve_task(_checks(task, "adaptive"))
    broken_between = check_dense_limits(nodes)
    assert any(m.startswith(f"{broken}:") for m in broken_between), broken_between
    assert check_dense_limits(adaptive) == []
    assert check_result_constraints(adaptive) == []
    ref = adaptive["solver"]["refinement"]
    assert ref["holds_everywhere"] and 1 <= len(ref["rounds"]) <= 3 and ref["check_times_s"]
    # more constraints: the refined optimum cannot beat the node-only one (both local minima
    # from the same start, the refinement warm from the node-only solution)
    assert adaptive["solver"]["objective"] >= nodes["solver"]["objective"] - 1e-8
    # same design vector layout, the seed's 75 variables
    assert adaptive["solver"]["n_variables"] == nodes["solver"]["n_variables"] == 75


def test_seed_task_default_holds_everywhere():
    r = solve_task(SEED_TASK)
    assert r["task"]["transcription"]["limit_checks"] == "adaptive"
    assert r["solver"]["success"] and r["solver"]["refinement"]["holds_everywhere"]
    assert check_dense_limits(r) == []
    assert check_result_constraints(r) == []


def test_the_dense_check_can_fail():
    r = solve_task(SEED_TASK)
    broken = copy.deepcopy(r)
    lo, hi = broken["model"]["joint_torque_limits_Nm"]["hip"]
    broken["trajectory"]["joint_torques_Nm"]["hip"][40] = lo * 1.01
    broken["trajectory"]["joint_angles_deg"]["knee"][60] = broken["model"]["joint_ranges_deg"]["knee"][1] + 1
    msgs = check_dense_limits(broken)
    assert any(m.startswith("torque: hip") for m in msgs) and any(m.startswith("range: knee") for m in msgs)
    # a box moved into the thigh
    moved = copy.deepcopy(r)
    k = 30
    knee, hip = moved["trajectory"]["points"]["knee"][k], moved["trajectory"]["points"]["hip"][k]
    cx, cy = (knee[0] + hip[0]) / 2, (knee[1] + hip[1]) / 2
    moved["trajectory"]["box_corners"][k] = [[cx - 0.1, cy - 0.1], [cx + 0.1, cy - 0.1], [cx + 0.1, cy + 0.1],
                                             [cx - 0.1, cy + 0.1]]
    assert any(m.startswith("collision:") for m in check_dense_limits(moved))
    # the box moved down into the table it started on (the start surface: top at the box's
    # bottom at t = 0, near edge under its centre), 5 cm deep, half way through the lift
    into = copy.deepcopy(r)
    c0 = np.asarray(r["trajectory"]["box_corners"][0])
    k = 60
    into["trajectory"]["box_corners"][k] = (c0 - [0.0, 0.05]).tolist()
    assert any(m.startswith("surface: the box enters the start table") for m in check_dense_limits(into))


def test_task_beyond_strength_names_the_joint_and_where():
    """45 kg on the seed lift, balance free (held, the balance bound rules it out first): no
    posture can hold the box at the pick-up within the torque limits, so the task is impossible
    and the reason names the joint, the end and how much more strength it needs."""
    task = dict(copy.deepcopy(SEED_TASK), box={**SEED_TASK["box"], "mass": 45.0}, balance="none")
    with pytest.raises(SolveFailed) as info:
        solve_task(task)
    msg = str(info.value)
    assert msg.startswith("impossible: ") and "strength" in msg, msg
    assert "at the pick-up" in msg or "at the put-down" in msg, msg
    assert any(f"the {j} strength" in msg for j in ("ankle", "knee", "hip", "shoulder", "elbow")), msg


def test_exchange_frees_only_the_slack_check_times():
    from liftsim import refine

    t = np.linspace(0.0, 1.0, 11)
    near = np.zeros(11)
    near[[2, 7]] = [0.5, 0.1]  # within NEAR of a limit at t = 0.2 and 0.7
    score = np.zeros(11)
    score[9] = 0.3  # broken at t = 0.9
    viol = {"t": t, "near": near, "score": score}
    assert refine.still_near(viol, [0.2, 0.4, 0.7, 0.9, 1.0]) == [0.2, 0.7, 0.9]


@pytest.mark.slow
def test_a_lift_that_fills_every_slot_holds_its_limits_by_exchanging_them():
    # the floor-to-bench lift (tests/solve/test_human_posture.py), 16 kg placed 55 cm out in 1.2 s:
    # its rounds need more check times than the largest slot solver has, so some are freed
    from test_human_posture import FLOOR_TO_BENCH

    r = solve_task(dict(FLOOR_TO_BENCH, box={**FLOOR_TO_BENCH["box"], "mass": 16.0},
                        end={**FLOOR_TO_BENCH["end"], "x": 0.55}, duration=1.2))
    s = r["solver"]
    assert "transcription_fallback" not in s and s["refinement"]["holds_everywhere"]
    times = [set(r_["check_times_s"]) for r_ in s["refinement"]["rounds"]]
    assert any(not a <= b for a, b in zip(times, times[1:])), "no check time was freed"
    assert check_dense_limits(r) == []
    assert check_result_constraints(r) == []


@pytest.mark.slow
def test_a_round_solved_again_counts_once(monkeypatch):
    """A limit-check round stopped at refine.ROUND_MAX_ITER and solved again by the retry solver
    leaves two entries in the refinement report, the first marked `retried`; the count of rounds
    (the rounds' budget, the failure message) counts it once. The floor-to-bench lift with 16 kg
    placed 70 cm out in 1.5 s, with the rounds' budget lowered to 20 iterations: both of its
    rounds take more."""
    from liftsim import refine

    from test_human_posture import FLOOR_TO_BENCH

    monkeypatch.setattr(refine, "ROUND_MAX_ITER", 20)
    task = copy.deepcopy(FLOOR_TO_BENCH)
    task["box"]["mass"], task["end"]["x"] = 16.0, 0.70
    rounds = solve_task(task)["solver"]["refinement"]["rounds"]
    retried = [k for k, r in enumerate(rounds) if r.get("retried")]
    assert retried, [r["iterations"] for r in rounds]
    for k in retried:  # the retried attempt ran to the budget and the next entry is its solve again
        assert rounds[k]["iterations"] == refine.ROUND_MAX_ITER and not rounds[k + 1].get("retried")
        assert rounds[k]["check_times_s"] == rounds[k + 1]["check_times_s"]
    assert refine.rounds_done(rounds) == len(rounds) - len(retried)
