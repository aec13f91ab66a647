"""The task form in workplace terms (NIOSH H and V in cm, presets, population percentile) in
Chromium: it is a view of the same JSON task as the model-frame fields (round trip both ways,
and against liftsim.problem.workplace), its ankle heights and percentiles are the engine's, and
the H and V it shows are the ones analysis.niosh reads from the solved wrist path."""

from __future__ import annotations

import os
from pathlib import Path

import httpx
import pytest

from _live import chromium_page, live_service
from liftsim.model.population import percentile_subject
from liftsim.problem.task import SEED_TASK, normalise_task
from liftsim.problem.workplace import ankle_height_m, from_workplace, to_workplace

pytestmark = [pytest.mark.slow, pytest.mark.e2e]

FORM_READY = "document.getElementById('field-box.mass')?.value === '9'"


@pytest.fixture(scope="module")
def svc():
    with live_service(n_workers=1) as s:
        yield s


@pytest.fixture
def page(svc):
    with chromium_page() as (pg, errors):
        pg.goto(svc.base_url + "/")
        pg.wait_for_function(FORM_READY)
        yield pg
        assert not errors


def _shown(page) -> dict:
    return page.evaluate("""() => Object.fromEntries(['start', 'end'].map(e => [e, {
        H_cm: Number(document.getElementById(`wp-${e}-H`).dataset.exact ?? document.getElementById(`wp-${e}-H`).value),
        V_cm: Number(document.getElementById(`wp-${e}-V`).dataset.exact ?? document.getElementById(`wp-${e}-V`).value)}]))""")


def _form_task(page) -> dict:
    return normalise_task(page.evaluate("window.__liftsim.formTask()"))


def test_workplace_and_model_frame_are_one_task(page):
    seed = normalise_task(SEED_TASK)
    wp = to_workplace(seed)
    shown = _shown(page)
    for end in ("start", "end"):
        assert shown[end]["H_cm"] == pytest.approx(wp[end]["H_cm"], abs=1e-9)
        assert shown[end]["V_cm"] == pytest.approx(wp[end]["V_cm"], abs=1e-9)
    assert _form_task(page) == seed

    # Entered in workplace terms: the same JSON task as the model frame's, and as the engine's conversion
    v0, v1 = round(wp["start"]["V_cm"], 2), round(wp["end"]["V_cm"], 2)
    for field, value in (("wp-start-H", "49"), ("wp-start-V", str(v0)), ("wp-end-H", "46"), ("wp-end-V", str(v1))):
        page.fill(f"#{field}", value)
    by_workplace = _form_task(page)
    assert by_workplace == seed
    assert from_workplace(seed, {"H_cm": 49, "V_cm": v0}, {"H_cm": 46, "V_cm": v1}) == seed

    # Entered in the model frame (advanced): the workplace fields follow
    page.click("#advanced-frame summary")
    page.fill("#field-start\\.x", "0.3")
    page.fill("#field-start\\.y", "0.5")
    shown = _shown(page)
    assert shown["start"]["H_cm"] == pytest.approx(30.0) and shown["start"]["V_cm"] == pytest.approx(50 + 100 * ankle_height_m("seed"))
    task = _form_task(page)
    assert task["start"] == {"x": 0.3, "y": 0.5}
    back = from_workplace(task, shown["start"], shown["end"])
    assert back == task
    labels = page.text_content("#schematic-start")
    assert "H 30" in labels and f"V {shown['start']['V_cm']:.0f}" in labels

    # balance: held by default, "none" when chosen (the task the form posts says which)
    assert task["balance"] == "feet"
    page.select_option("#field-balance", "none")
    assert _form_task(page)["balance"] == "none"


def test_subject_presets_and_percentiles(page):
    # A taller subject keeps the hands where they are in the workplace; y moves with the ankle height
    page.check("#subject-scaled")
    page.fill("#field-subject\\.stature_m", "1.85")
    page.fill("#field-subject\\.mass_kg", "80")
    task = _form_task(page)
    assert page.evaluate("window.__liftsim.workplace.ankleHeightM({stature_m: 1.85, mass_kg: 80})") == pytest.approx(
        ankle_height_m(task["subject"]), abs=1e-12)
    assert page.evaluate("window.__liftsim.workplace.ankleHeightM('seed')") == pytest.approx(ankle_height_m("seed"), abs=1e-12)
    wp = to_workplace(task)
    seed_wp = to_workplace(normalise_task(SEED_TASK))
    assert wp["start"]["V_cm"] == pytest.approx(seed_wp["start"]["V_cm"], abs=1e-3)
    assert task["start"]["y"] == pytest.approx(seed_wp["start"]["V_cm"] / 100 - ankle_height_m(task["subject"]), abs=1e-6)

    # Population percentile: the engine's numbers for that sex and percentile
    page.check("#subject-percentile-kind")
    page.select_option("#subject-sex", "women")
    page.select_option("#subject-percentile", "5")
    task = _form_task(page)
    want = percentile_subject("women", 5)
    assert task["subject"]["stature_m"] == pytest.approx(want["stature_m"], abs=5e-4)
    assert task["subject"]["mass_kg"] == pytest.approx(want["mass_kg"], abs=0.05)
    assert task["subject"]["stature_m"] < 1.61 < percentile_subject("women", 95)["stature_m"]  # below / above the mean

    # Preset floor -> table: box on the floor, then on a 75 cm table (hands at the box's centre)
    page.select_option("#wp-preset", "floor-table")
    shown = _shown(page)
    half_box_cm = 50 * task["box"]["height"]
    assert shown["start"]["V_cm"] == pytest.approx(half_box_cm, abs=0.006)
    assert shown["end"]["V_cm"] == pytest.approx(75 + half_box_cm, abs=0.006)
    task = _form_task(page)
    assert task["start"]["y"] == pytest.approx(shown["start"]["V_cm"] / 100 - ankle_height_m(task["subject"]), abs=1e-6)
    assert page.locator("[data-surface='start:floor']").count() == 1 and page.locator("[data-surface='end:table']").count() == 1
    page.select_option("#wp-preset", "table-shoulder")
    assert _shown(page)["end"]["V_cm"] == pytest.approx(81.8 * task["subject"]["stature_m"], abs=0.006)
    folder = os.environ.get("LIFTSIM_E2E_SHOTS")
    if folder:
        page.locator("#task-form").screenshot(path=str(Path(folder) / "form-workplace.png"))


def test_h_and_v_shown_are_those_of_analysis_niosh(svc, page):
    shown = _shown(page)
    page.click("#submit-task")
    page.wait_for_function("document.body.dataset.resultReady", timeout=180_000)
    job_id = page.evaluate("document.body.dataset.resultReady")
    with httpx.Client(base_url=svc.base_url) as c:
        niosh = c.get(f"/api/v1/jobs/{job_id}/result").raise_for_status().json()["analysis"]["niosh"]
    for end, key in (("start", "origin"), ("end", "destination")):
        assert shown[end]["H_cm"] == pytest.approx(niosh[key]["H_cm"], abs=1e-6)
        assert shown[end]["V_cm"] == pytest.approx(niosh[key]["V_cm"], abs=1e-6)
