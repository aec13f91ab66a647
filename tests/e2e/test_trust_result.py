"""What the result view says first, in Chromium: one verdict on the task with its reasons worst
first (the solver's status in the details), the LI bands in distinct colours, a joint at its
strength limit in red, and "balance" meaning the centre of pressure of body and box everywhere,
the seed's TMA shown as the body without the box and never as a red balance failure."""

from __future__ import annotations

import copy
import json
import re

import pytest

from _live import chromium_page, live_service
from liftsim.problem.constraints import BALANCE_MARGIN_M
from liftsim.problem.task import SEED_TASK

pytestmark = [pytest.mark.slow, pytest.mark.e2e]


@pytest.fixture(scope="module")
def svc():
    with live_service(n_workers=1) as s:
        yield s


@pytest.fixture(scope="module")
def job(svc):
    return svc.solved(SEED_TASK)


@pytest.fixture
def page(svc):
    with chromium_page() as (pg, errors):
        yield pg
        assert not errors


def _open(page, svc, job_id, result=None):
    """The result view of `job_id`; `result` replaces the API's answer (a variant of the real one)."""
    if result is not None:
        page.route(f"**/api/v1/jobs/{job_id}/result", lambda route: route.fulfill(
            status=200, content_type="application/json", body=json.dumps(result)))
    page.goto("about:blank")  # a fresh page load each time (a hash alone would not reload)
    page.goto(f"{svc.base_url}/#/jobs/{job_id}")
    page.wait_for_function(f"document.body.dataset.resultReady === '{job_id}'", timeout=60_000)


def test_the_result_opens_with_one_verdict_and_its_reasons_worst_first(svc, page, job):
    job_id, result = job
    _open(page, svc, job_id)
    overall = result["analysis"]["overall"]
    # the verdict is the first thing after the title, above the summary and the scene
    first = page.evaluate("document.querySelector('section.result .overall-host').nextElementSibling.className")
    assert first == "result-top"
    v = page.locator("#verdict-overall").bounding_box()
    assert v["y"] < page.locator("#summary").bounding_box()["y"]
    assert page.inner_text("#verdict-headline") == overall["headline"]
    assert page.get_attribute("#verdict-overall", "data-level") == overall["level"]
    reasons = page.locator("#verdict-reasons li")
    assert reasons.all_inner_texts() == [r["text"] for r in overall["reasons"]]
    topics = [reasons.nth(i).get_attribute("data-topic") for i in range(reasons.count())]
    assert topics == [r["topic"] for r in overall["reasons"]] and set(topics) >= {"niosh", "low_back", "strength", "balance"}
    levels = [reasons.nth(i).get_attribute("data-level") for i in range(reasons.count())]
    order = ["bad", "high", "warn", "ok"]
    assert levels == sorted(levels, key=order.index)  # worst first
    # the solver's success is a detail, not the first word
    assert not page.locator("#solver-details").evaluate("d => d.open")
    assert "Success" not in page.inner_text("#summary").split("Solver details")[0]


def _variant(result, LI=None, women_capable=None):
    r = copy.deepcopy(result)
    a = r["analysis"]
    if LI is not None:
        a["niosh"]["LI"] = LI
    if women_capable is not None:
        a["capable"]["women"].update(percent=women_capable, joint="knee")
    from liftsim.analysis.overall import overall
    a["overall"] = overall(a, r["solver"])
    return r


def test_li_bands_have_their_own_colours_and_a_lift_few_women_can_do_is_red(svc, page, job):
    job_id, result = job
    colours = {}
    for LI in (0.8, 1.56, 2.60, 3.2):
        _open(page, svc, job_id, _variant(result, LI=LI))
        colours[LI] = (page.get_attribute("#summary-li", "class"),
                       page.eval_on_selector("#summary-li", "e => getComputedStyle(e).color"),
                       page.get_attribute("#verdict-reasons li[data-topic=niosh]", "data-level"))
        page.unroute(f"**/api/v1/jobs/{job_id}/result")
    assert [c[0] for c in colours.values()] == ["ok", "warn", "high", "bad"]
    assert len({c[1] for c in colours.values()}) == 4  # four different colours on screen
    assert colours[1.56][1] != colours[2.60][1]
    assert [c[2] for c in colours.values()] == ["ok", "warn", "high", "bad"]

    _open(page, svc, job_id, _variant(result, women_capable=10.0))
    assert page.get_attribute("#verdict-overall", "data-level") == "bad"
    first = page.locator("#verdict-reasons li").first
    assert first.get_attribute("data-topic") == "strength" and first.get_attribute("class") == "bad"
    assert re.search(r"10 % of women and \d+ % of men are strong enough \(women's limit: the knee at t = \d\.\d\d s",
                     first.inner_text())


def test_balance_is_the_centre_of_pressure_and_the_tma_is_not_a_red_failure(svc, page):
    # the seed lift under the seed's ankle objective: its TMA (body without the box) behind the heel, balanced
    job_id, result = svc.solved({**SEED_TASK, "objective": "ankle_torque"})
    bal = result["analysis"]["balance"]
    assert bal["min_margin_m"] < 0 < bal["min_cop_margin_m"]
    _open(page, svc, job_id)
    summary = page.inner_text("#summary")
    assert "Balance (centre of pressure)" in summary
    if abs(bal["min_cop_margin_m"] - BALANCE_MARGIN_M) > 0.001:
        assert page.inner_text("#summary-balance") == f"{bal['min_cop_margin_m'] * 100:.1f} cm"
    else:  # at the margin the solve holds: said as the model's bound (test_pages_second_pass.py)
        assert "whole length of the foot" in page.inner_text("#summary-balance")
    assert "bad" not in (page.get_attribute("#summary-margin", "class") or "")
    # the seed's TMA is the model's index: under the solver details, not among the readings
    assert "Seed TMA" not in summary and page.locator("#solver-details #summary-margin").count() == 1
    assert "Min balance margin" not in summary
    # every line that says "balance" is about the centre of pressure
    for line in page.locator("#verdict-reasons li, #verdicts li").all_inner_texts():
        if line.lower().startswith("balance"):
            assert "centre of pressure" in line and "TMA" not in line
    # the TMA's time words hold at every sample
    tma_line = next(x for x in page.locator("#verdicts li").all_inner_texts() if "seed TMA" in x)
    assert tma_line.startswith("Not a balance verdict")
    assert "leaves" not in tma_line
    # the chart: the centre of pressure is the balance line, the TMA named as the body without the box
    labels = page.evaluate("window.__liftsim.charts.tma.chart.series.map(s => s.label)")
    assert "centre of pressure (balance)" in labels and "seed TMA: body without the box" in labels and "TMA" not in labels


def test_dynamic_and_static_compression_are_explained(svc, page, job):
    job_id, result = job
    _open(page, svc, job_id)
    lb = result["analysis"]["low_back"]
    note = page.inner_text("#compression-note")
    assert f"{lb['peak_compression_N']:.0f} N" in note and f"{lb['peak_static_compression_N']:.0f} N" in note
    assert "inertia" in note
