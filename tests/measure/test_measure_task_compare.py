"""Task extraction and the prediction-vs-measurement comparison, checked against independent
computations: synthetic traces with known events, identical lifts, known offsets, an analytic
phase-shift RMSE, the force plates' COP and the source's own L5/S1 moments."""

from __future__ import annotations

import copy
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _data import millard  # noqa: E402

from liftsim.measure import MeasuredLift  # noqa: E402
from liftsim.measure.compare import compare_lift, normalised, series_errors  # noqa: E402
from liftsim.measure.motion import measured_result  # noqa: E402
from liftsim.measure.task import extract_task, lift_phase  # noqa: E402
from liftsim.problem.task import Task  # noqa: E402


def _synthetic(t_off=1.0, t_on=2.0):
    """A box lifted from (0.4, 0.1) to (0.3, 0.8) between t_off and t_on by a smoothstep, with a
    figure whose wrist carries it 0.2 m higher; the ankle sits at (0.05, 0.08)."""
    t = np.arange(0, 3.0001, 0.01)
    s = np.clip((t - t_off) / (t_on - t_off), 0, 1)
    s = s * s * (3 - 2 * s)
    box = np.stack([0.4 - 0.1 * s, 0.1 + 0.7 * s], axis=1)
    wrist = box + [0.0, 0.2]
    ankle = np.tile([0.05, 0.08], (len(t), 1))
    pts = {"ankle": ankle, "knee": ankle + [0.05, 0.45], "hip": ankle + [0.0, 0.9], "shoulder": ankle + [0.0, 1.4],
           "elbow": wrist + [-0.1, 0.3], "wrist": wrist}
    return MeasuredLift.model_validate({
        "t_s": t.tolist(), "points": {k: v.tolist() for k, v in pts.items()}, "box_com": box.tolist(),
        "subject": {"stature_m": 1.75, "mass_kg": 75.0}, "box": {"mass_kg": 10, "depth_m": 0.3, "height_m": 0.3}})


def test_lift_phase_finds_known_events():
    m = _synthetic()
    ph = lift_phase(m)
    assert ph.traced == "box_com"
    # the documented events, solved on the smoothstep itself: the last sample within 2 mm of
    # the rest height, and the first sample within 1 cm of the final position
    S = lambda u: u * u * (3 - 2 * u)  # noqa: E731
    t_rest = 1.0 + brentq(lambda u: 0.7 * S(u) - 0.002, 0, 0.5)
    t_settle = 1.0 + brentq(lambda u: np.hypot(0.1, 0.7) * (1 - S(u)) - 0.01, 0.5, 1)
    assert t_rest - 0.01 < ph.t_start_s <= t_rest
    assert t_settle <= ph.t_end_s < t_settle + 0.01
    task = extract_task(m, ph)
    Task.model_validate(task)
    wr = np.asarray(m.points["wrist"]) - [0.05, 0.08]
    assert task["start"] == {"x": pytest.approx(wr[ph.i_start, 0], abs=1e-4), "y": pytest.approx(wr[ph.i_start, 1], abs=1e-4)}
    assert task["end"] == {"x": pytest.approx(wr[ph.i_end, 0], abs=1e-4), "y": pytest.approx(wr[ph.i_end, 1], abs=1e-4)}
    assert task["duration"] == pytest.approx(ph.t_end_s - ph.t_start_s, abs=1e-4)
    assert task["subject"] == {"stature_m": 1.75, "mass_kg": 75.0, "table": "de_leva_1996"}
    no_box = MeasuredLift.model_validate({**m.model_dump(exclude_none=True), "box_com": None})
    assert lift_phase(no_box).traced == "wrist" and lift_phase(no_box).i_start == ph.i_start


@pytest.mark.parametrize("n", [1, 2, 3])
def test_millard_lift_phase(n):
    m = millard(n)
    ph = lift_phase(m)
    box = np.asarray(m.box_com)
    assert np.all(np.abs(box[: ph.i_start + 1, 1] - box[0, 1]) <= 0.002)  # at rest before
    assert box[ph.i_start + 3, 1] > box[0, 1] + 0.002  # moving right after
    assert np.all(np.hypot(*(box[ph.i_end:] - box[-1]).T) <= 0.01)  # placed after
    assert 1.0 < ph.duration_s < 1.5


def test_series_errors_against_analytic_values():
    s = np.linspace(0, 1, 101)
    a = np.sin(2 * np.pi * s)
    assert series_errors(a, a) == {"rmse": 0.0, "correlation": pytest.approx(1.0), "start_error": 0.0,
                                   "end_error": 0.0, "max_abs_error": 0.0}
    e = series_errors(a + 5.0, a)
    assert e["rmse"] == pytest.approx(5.0) and e["correlation"] == pytest.approx(1.0)
    assert e["start_error"] == pytest.approx(5.0) and e["end_error"] == pytest.approx(5.0)
    d = 0.5  # RMS of sin(x) - sin(x + d) over a period is sqrt(2)·|sin(d/2)|
    b = np.sin(2 * np.pi * s + d)
    assert series_errors(a, b)["rmse"] == pytest.approx(np.sqrt(2) * np.sin(d / 2), rel=0.01)
    assert series_errors(a, b)["correlation"] == pytest.approx(np.cos(d), abs=0.01)


def test_identical_lift_gives_zero_error_and_an_offset_gives_its_rmse():
    m = millard(1)
    task = extract_task(m)
    ph = lift_phase(m)
    same = measured_result(m, task, ph.window, cutoff_Hz=None)  # the measurement as a "prediction"
    c = compare_lift(same, m, ph, with_verdicts=False)
    wrist0, wrist1 = c["measured"]["points"]["wrist"][0], c["measured"]["points"]["wrist"][-1]
    assert wrist0 == pytest.approx([task["start"]["x"], task["start"]["y"]], abs=1e-4)  # ankle frame
    assert wrist1 == pytest.approx([task["end"]["x"], task["end"]["y"]], abs=1e-4)
    for table in ("joint_angles", "segment_angles"):
        for row in c[table]["per_angle"].values():
            assert row["rmse"] < 1e-6 and row["correlation"] == pytest.approx(1.0)
    shifted = copy.deepcopy(same)
    tr = shifted["trajectory"]
    tr["joint_angles_deg"]["knee"] = (np.asarray(tr["joint_angles_deg"]["knee"]) + 7.0).tolist()
    tr["body_angle_deg"]["thigh"] = (np.asarray(tr["body_angle_deg"]["thigh"]) + 7.0).tolist()
    c2 = compare_lift(shifted, m, ph, with_verdicts=False)
    assert c2["joint_angles"]["per_angle"]["knee"]["rmse"] == pytest.approx(7.0, abs=1e-6)
    assert c2["joint_angles"]["per_angle"]["knee"]["start_error"] == pytest.approx(7.0, abs=1e-6)
    assert c2["joint_angles"]["per_angle"]["hip"]["rmse"] < 1e-6
    assert c2["segment_angles"]["mean_rmse_deg"] == pytest.approx(7.0 / 5, abs=1e-6)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_measured_verdicts_against_force_plates_and_the_sources_l5s1(n):
    """Inverse dynamics of the measured motion on the scaled body against what the lab measured
    and computed itself:
    (1) its TMA follows the measured COP (quasi-static lift: the COP is the COM's ground
        projection plus an inertial term);
    (2) the analysis's L5/S1 moment follows the source's own top-down L5/S1 moment in time and
        sign. It is of the same size: it differs by the body model (segment table, rigid trunk)
        and the grip (the box rides on the wrist here, about 4 cm behind and 24 cm above the
        real box centre). The hip's moment, further below, is larger still."""
    m = millard(n)
    ph = lift_phase(m)
    task = extract_task(m, ph)
    same = measured_result(m, task, ph.window)
    c = compare_lift(same, m, ph)
    assert c["cop_vs_tma"]["measured_tma_rmse_m"] < 0.02
    a = c["measured_analysis"]
    assert {"niosh", "low_back", "balance", "joint_load", "verdicts"} <= set(a)
    t_meas = np.asarray(m.t_s)[ph.window]
    ref = normalised(t_meas, np.asarray(m.reference_series["l5s1_moment_top_down_Nm"])[ph.window])
    l5s1 = normalised(same["trajectory"]["t"], a["low_back"]["moment_Nm"])
    hip = normalised(same["trajectory"]["t"], same["trajectory"]["joint_torques_Nm"]["hip"])
    assert np.corrcoef(l5s1, ref)[0, 1] > 0.98
    assert np.corrcoef(hip, ref)[0, 1] > 0.98
    assert hip.min() < l5s1.min() < 0 and ref.min() < 0  # extension throughout the peak
    assert 0.8 < l5s1.min() / ref.min() < 1.4
    assert a["low_back"]["peak_moment_Nm"] == pytest.approx(float(l5s1.min()), rel=0.02)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_the_comparison_body_puts_the_model_cop_on_the_force_plates(n):
    """The centre of pressure of body and box of the measured motion (analysis/balance.py) against
    the force plates, which no part of the model saw. On the body scaled from stature and mass
    (de Leva proportions) it is 3.5-4.8 cm off on average, because the scaled segments put the
    masses elsewhere than the recorded joint centres do; on the comparison body (`body:
    "recording"`, the recording's segment lengths) it follows the plates within 2 cm RMSE, with
    a bias under 1 cm."""
    m = millard(n)
    ph = lift_phase(m)
    errors = {}
    for body in ("scaled", "recording"):
        task = extract_task(m, ph, body=body)
        c = compare_lift(measured_result(m, task, ph.window), m, ph)
        model, plate = (np.asarray(c["cop_vs_tma"][k]) for k in ("measured_model_cop_m", "measured_cop_x_m"))
        errors[body] = (c["cop_vs_tma"]["measured_model_cop_rmse_m"], float(np.mean(model - plate)))
        assert errors[body][0] == pytest.approx(float(np.sqrt(np.mean((model - plate) ** 2))), rel=1e-9)
    assert errors["recording"][0] < 0.02 and abs(errors["recording"][1]) < 0.01, errors
    assert errors["scaled"][0] > 2 * errors["recording"][0], errors


def test_static_posture_has_only_gravity_torques():
    """qd = qdd = 0 -> inverse dynamics equals the static torques (a physical invariant)."""
    m0 = millard(1)
    n = 60
    pts = {k: [v[100]] * n for k, v in m0.points.items()}
    m = MeasuredLift.model_validate({"t_s": np.linspace(0, 1.2, n).tolist(), "points": pts,
                                     "subject": m0.subject.model_dump(), "box": m0.box.model_dump()})
    task = {"box": {"depth": 0.25, "height": 0.35, "mass": 15.0}, "start": {"x": 0.3, "y": 0.3},
            "end": {"x": 0.3, "y": 0.8}, "duration": 1.2, "subject": {"stature_m": 1.73, "mass_kg": 81.68}}
    r = measured_result(m, task)
    for j, tau in r["trajectory"]["joint_torques_Nm"].items():
        assert np.allclose(tau, r["trajectory"]["joint_torques_static_Nm"][j], atol=1e-6)
    assert abs(r["trajectory"]["joint_torques_Nm"]["hip"][0]) > 50  # a stooped posture loads the hip
