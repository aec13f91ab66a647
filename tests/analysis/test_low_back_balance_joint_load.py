"""Low-back compression, balance margin and joint load on synthetic results whose torques come
from finite differences of the potential energy (independent of the engine)."""

import math

import numpy as np
import pytest

from liftsim.analysis import analyse
from liftsim.analysis.balance import margin_m
from liftsim.analysis.joint_load import torque_ratio
from liftsim.analysis.low_back import ACTION_LIMIT_N, MOMENT_ARM_M, compression_N
from liftsim.analysis.lumbar import published_split, split_trunk
from synthetic import SEED, G, kinematics, make_result, squat_lift

UPPER = SEED["trunk"][1] + SEED["head"][1] + SEED["upper_arm"][1] + SEED["forearm"][1]


def test_upright_arms_hanging_compression_is_the_weight_above_l5s1():
    # upright, arms hanging: every upper-body COM is straight above/below L5/S1 -> M = 0
    res = make_result(lambda s: (0, 0, 0, 0, 0), box_mass=0.0)
    lb = analyse(res)["low_back"]
    cut = split_trunk(*(SEED["trunk"][i] for i in (0, 1, 2, 3)), published_split())
    above = cut["upper_mass_kg"] + SEED["head"][1] + SEED["upper_arm"][1] + SEED["forearm"][1]
    assert lb["mass_above_l5s1_kg"] == pytest.approx(above)
    assert max(abs(m) for m in lb["moment_Nm"]) < 1e-6
    assert lb["peak_compression_N"] == pytest.approx(above * G, rel=1e-9)
    assert lb["peak_static_compression_N"] == pytest.approx(above * G, rel=1e-9)
    # the hip-based figure carries the whole upper body
    assert lb["hip_based"]["peak_compression_N"] == pytest.approx(UPPER * G, rel=1e-9)


def test_horizontal_trunk_matches_hand_statics():
    # trunk horizontal (hip flexed 90 deg), arms hanging vertically, 10 kg box at the wrist
    q = (0, 0, 90, 90, 0)
    res = make_result(lambda s: q, box_mass=10.0)
    p, com, _ = kinematics(q)
    hip = p["hip"]
    L_T = SEED["trunk"][0]
    cut = split_trunk(L_T, SEED["trunk"][1], SEED["trunk"][2], SEED["trunk"][3], published_split())
    s_L = cut["l5s1_from_hip_m"]
    # moment of the weights about L5/S1, by hand: m g x-distance; the extensors resist it
    arm = cut["upper_mass_kg"] * (cut["upper_com_m"] - s_L) + SEED["head"][1] * (L_T + SEED["head"][2] - s_L) \
        + (SEED["upper_arm"][1] + SEED["forearm"][1] + 10.0) * (L_T - s_L)
    lb = analyse(res)["low_back"]
    assert lb["moment_Nm"][0] == pytest.approx(-G * arm, rel=1e-6)  # extension (negative) torque
    assert lb["l5s1_point"][0] == pytest.approx([hip[0] + s_L, hip[1]])
    assert com["trunk"][0] - hip[0] == pytest.approx(SEED["trunk"][2])
    # cos(90 deg) = 0: compression is the muscle force alone
    assert lb["compression_N"][0] == pytest.approx(G * arm / MOMENT_ARM_M, rel=1e-6)
    assert lb["trunk_from_vertical_deg"][0] == pytest.approx(90.0)
    # the hip-based figure, by hand about the hip, as before
    arm_hip = SEED["trunk"][1] * SEED["trunk"][2] + SEED["head"][1] * (L_T + SEED["head"][2]) \
        + (SEED["upper_arm"][1] + SEED["forearm"][1] + 10.0) * L_T
    assert lb["hip_based"]["moment_Nm"][0] == pytest.approx(-G * arm_hip, rel=1e-6)
    assert lb["hip_based"]["compression_N"][0] == pytest.approx(G * arm_hip / MOMENT_ARM_M, rel=1e-6)


def test_compression_formula_chaffin():
    c = compression_N(np.array([-100.0, 100.0]), np.array([60.0, 0.0]), 400.0, 100.0)
    assert c.tolist() == pytest.approx([100 / 0.05 + 500 * 0.5, 100 / 0.05 + 500])


def test_a_fast_lift_raises_the_dynamic_peak_over_the_static_and_says_when():
    lb = analyse(make_result(squat_lift, duration=0.6))["low_back"]
    assert lb["peak_compression_N"] > lb["peak_static_compression_N"]
    assert lb["dynamic_over_static"] > 1
    assert 0 <= lb["peak_time_s"] <= 0.6
    assert lb["site"] == "L5/S1" and "de Leva" in lb["site_source"] and "Dumas" in lb["site_source"]
    assert lb["action_limit_N"] == ACTION_LIMIT_N and lb["max_limit_N"] == 6400
    assert "joint velocities and accelerations" in lb["acceleration_source"]


def test_heavier_box_raises_compression_and_li_synthetic():
    light, heavy = (analyse(make_result(squat_lift, box_mass=m)) for m in (5.0, 15.0))
    assert heavy["low_back"]["peak_compression_N"] > light["low_back"]["peak_compression_N"]
    assert heavy["niosh"]["LI"] > light["niosh"]["LI"]


def test_balance_margin_sign_and_min():
    m = margin_m(np.array([-0.1, -0.05, 0.0, 0.075, 0.2, 0.25]), -0.05, 0.20)
    assert m.tolist() == pytest.approx([-0.05, 0.0, 0.05, 0.125, 0.0, -0.05])
    res = make_result(squat_lift)
    b = analyse(res)["balance"]
    tma = np.asarray(res["trajectory"]["tma"])
    assert b["min_margin_m"] == pytest.approx(min(np.min(tma + 0.05), np.min(0.20 - tma)))
    assert b["inside_throughout"] == (b["min_margin_m"] >= 0)
    assert b["min_margin_time_s"] in res["trajectory"]["t"]


def test_torque_ratio_uses_the_limit_on_the_side_of_the_sign():
    r = torque_ratio(np.array([-95.0, 0.0, 92.5]), -190.0, 185.0)
    assert r.tolist() == pytest.approx([0.5, 0.0, 0.5])
    with pytest.raises(ValueError):
        torque_ratio(np.array([1.0]), 10.0, 20.0)


def test_joint_load_peaks_rms_and_active_limits():
    res = make_result(squat_lift)
    res["solver"]["active_limits"] = [{"kind": "torque", "joint": "hip", "side": "lower"}]
    jl = analyse(res)["joint_load"]
    hip = np.asarray(res["trajectory"]["joint_torques_Nm"]["hip"])
    ratio = np.where(hip >= 0, hip / 185.0, hip / -190.0)
    assert jl["joints"]["hip"]["peak_ratio"] == pytest.approx(ratio.max())
    assert jl["joints"]["hip"]["rms_ratio"] == pytest.approx(math.sqrt(np.mean(ratio ** 2)))
    assert jl["joints"]["hip"]["rms_torque_Nm"] == pytest.approx(math.sqrt(np.mean(hip ** 2)))
    assert jl["peak_torque_ratio"] == max(j["peak_ratio"] for j in jl["joints"].values())
    assert jl["active_limits"] == res["solver"]["active_limits"]


def test_analyse_summary_and_verdict_lines():
    a = analyse(make_result(squat_lift))
    assert set(a) >= {"niosh", "low_back", "balance", "joint_load", "summary", "verdicts"}
    assert a["summary"]["LI"] == a["niosh"]["LI"]
    assert any(line.startswith("NIOSH lifting index") for line in a["verdicts"])
    assert any(line.startswith("L5/S1 compression peaks at") for line in a["verdicts"])
    assert a["verdicts"][:len(a["overall"]["reasons"])] == [r["text"] for r in a["overall"]["reasons"]]
