"""Two result-page / form defects, in Chromium against the real server:

1. the result summary's labels and values stay side by side or stacked, never on top of each
   other, at 1400 and 1000 px (a value column sized `auto` once took a sentence's whole width and
   squeezed the labels to nothing, one word a line, drawn over the values);
2. the form's Subject group sets `subject.sex` and `subject.strength_percentile`, leaves them out
   at their defaults (female, 50), loads them back from a stored task and keeps them across a
   reload; a submitted job stores them.
"""

from __future__ import annotations

import copy
import json

import httpx
import pytest

from _live import chromium_page, live_service
from liftsim.problem.constraints import BALANCE_MARGIN_M
from liftsim.problem.task import DEFAULT_SEX, DEFAULT_STRENGTH_PERCENTILE, SEED_TASK

pytestmark = [pytest.mark.slow, pytest.mark.e2e]
FORM_READY = "document.getElementById('field-box.mass')?.value === '9'"

# every label/value pair of the summary's first list: boxes, and whether a label's text overruns it
PAIRS = """() => [...document.querySelectorAll('#summary .summary-inner > dl > dt')].map(dt => {
  const dd = dt.nextElementSibling, a = dt.getBoundingClientRect(), b = dd.getBoundingClientRect();
  const box = r => ({x: r.x, y: r.y, w: r.width, h: r.height});
  return {label: dt.textContent, dt: box(a), dd: box(b), overrun: dt.scrollWidth > dt.clientWidth + 1,
          words: dt.textContent.trim().split(/\\s+/).length};
})"""


def _intersect(a: dict, b: dict) -> bool:
    return a["x"] < b["x"] + b["w"] and b["x"] < a["x"] + a["w"] and a["y"] < b["y"] + b["h"] and b["y"] < a["y"] + a["h"]


def _line_height(page) -> float:
    return page.evaluate("parseFloat(getComputedStyle(document.querySelector('#summary dt')).lineHeight)")


@pytest.fixture(scope="module")
def solved():
    with live_service(n_workers=1) as svc:
        job_id, result = svc.solved(SEED_TASK)
        yield svc, job_id, result


@pytest.mark.parametrize("width", [1400, 1000])
@pytest.mark.parametrize("at_bound", [True, False], ids=["balance-at-the-held-margin", "as-solved"])
def test_summary_labels_and_values_never_overlap(solved, width, at_bound):
    svc, job_id, result = solved
    result = copy.deepcopy(result)
    if at_bound:  # the reading that is a sentence: the centre of pressure on the model's own margin
        result["task"]["balance"] = "feet"
        result["analysis"]["balance"]["min_cop_margin_m"] = BALANCE_MARGIN_M
    with chromium_page(width=width) as (page, errors):
        page.route(f"**/api/v1/jobs/{job_id}/result", lambda route: route.fulfill(
            status=200, content_type="application/json", body=json.dumps(result)))
        page.goto(f"{svc.base_url}/#/jobs/{job_id}")
        page.wait_for_function(f"document.body.dataset.resultReady === '{job_id}'", timeout=60_000)
        if at_bound:
            assert "whole length of the foot" in page.inner_text("#summary-balance")
        card = page.locator("#summary").bounding_box()
        assert card["width"] >= 280
        pairs = page.evaluate(PAIRS)
        assert [p["label"].split(" ")[0] for p in pairs][:3] == ["NIOSH", "L5/S1", "Balance"]
        line = _line_height(page)
        for p in pairs:
            assert not _intersect(p["dt"], p["dd"]), p
            assert not p["overrun"], p
            # a label is read in lines of words, not one word a line
            assert p["dt"]["w"] >= 0.4 * (card["width"] - 24), p
            assert p["dt"]["h"] <= 3 * line, p
        # each pair ends before the next one starts, and the list before the peak-torque table
        for a, b in zip(pairs, pairs[1:]):
            assert max(a["dt"]["y"] + a["dt"]["h"], a["dd"]["y"] + a["dd"]["h"]) <= min(b["dt"]["y"], b["dd"]["y"]) + 0.5
        last = pairs[-1]
        assert max(last["dt"]["y"] + last["dt"]["h"], last["dd"]["y"] + last["dd"]["h"]) <= page.locator("#summary-peaks").bounding_box()["y"] + 0.5
        assert not errors


def _subject(page) -> dict:
    return page.evaluate("window.__liftsim.formTask()")["subject"]


def test_the_strength_fields_set_the_stored_subject():
    with live_service(n_workers=0) as svc, chromium_page() as (page, errors):
        page.goto(svc.base_url + "/")
        page.wait_for_function(FORM_READY)
        assert DEFAULT_SEX == "female" and DEFAULT_STRENGTH_PERCENTILE == 50
        assert page.input_value("#field-subject\\.sex") == "female"
        assert page.input_value("#field-subject\\.strength_percentile") == "50"
        subject = _subject(page)
        assert isinstance(subject, dict) and "sex" not in subject and "strength_percentile" not in subject
        # next to the capacity ("Strength") select, in the Subject group
        assert page.locator("#group-subject #field-subject\\.sex").count() == 1
        assert page.locator("#group-subject #field-capacity").count() == 1

        page.select_option("#field-subject\\.sex", "male")
        page.fill("#field-subject\\.strength_percentile", "5")
        assert {k: _subject(page).get(k) for k in ("sex", "strength_percentile")} == {"sex": "male", "strength_percentile": 5}
        # the browser says what the API would: 1-99
        page.fill("#field-subject\\.strength_percentile", "100")
        assert "less than or equal to 99" in page.inner_text("#error-subject\\.strength_percentile")
        page.fill("#field-subject\\.strength_percentile", "5")

        # kept across a reload, like the rest of the form
        page.reload()
        page.wait_for_function("document.getElementById('field-subject.sex')?.value === 'male'")
        assert page.input_value("#field-subject\\.strength_percentile") == "5"

        with page.expect_response(lambda r: r.url.endswith("/api/v1/jobs") and r.request.method == "POST") as resp:
            page.click("#submit-task")
        job = resp.value.json()
        assert resp.value.status == 202
        assert job["task"]["subject"]["sex"] == "male" and job["task"]["subject"]["strength_percentile"] == 5
        stored = httpx.get(f"{svc.base_url}/api/v1/jobs/{job['id']}").raise_for_status().json()["task"]["subject"]
        assert stored["sex"] == "male" and stored["strength_percentile"] == 5

        # back at the defaults: left out of the task
        page.click("#reset-task")
        page.wait_for_function("document.getElementById('field-subject.sex')?.value === 'female'")
        assert page.input_value("#field-subject\\.strength_percentile") == "50"
        subject = _subject(page)
        assert "sex" not in subject and "strength_percentile" not in subject

        # loaded back from the stored task (Re-run)
        page.locator(f"#job-{job['id']} button.rerun").click()
        page.wait_for_function("document.getElementById('field-subject.sex')?.value === 'male'")
        assert page.input_value("#field-subject\\.strength_percentile") == "5"

        # a population body of women or men is given that sex's strength, which the user may still change
        page.check("#subject-percentile-kind")
        page.select_option("#subject-sex", "women")
        assert _subject(page).get("sex") is None  # a woman's: the default, left out
        page.select_option("#subject-sex", "men")
        assert _subject(page)["sex"] == "male"
        page.select_option("#field-subject\\.sex", "female")
        assert _subject(page).get("sex") is None

        # the seed body carries neither: the fields give way to a note
        page.check("#subject-seed")
        assert _subject(page) == "seed"
        assert not page.locator("#field-subject\\.sex").is_visible()
        assert page.locator("#strength-seed-note").is_visible()
        assert not errors
