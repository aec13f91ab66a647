"""The task typed is the task solved, in Chromium: the H and V fields (and every numeric field)
keep what was typed while they have focus, a value that cannot be used stays on screen with its
reason next to it in cm, the form refuses to solve while any field is unusable, and an API error
about a model-frame coordinate (m from the ankle joint) lands on the H or V field in cm."""

from __future__ import annotations

import copy
import json

import httpx
import pytest

from _live import chromium_page, live_service
from liftsim.problem.task import SEED_TASK, normalise_task
from liftsim.problem.workplace import to_workplace

pytestmark = [pytest.mark.slow, pytest.mark.e2e]

FORM_READY = "document.getElementById('field-box.mass')?.value === '9'"


@pytest.fixture(scope="module")
def svc():
    with live_service(n_workers=0) as s:  # the tests read what is sent; nothing needs solving
        yield s


@pytest.fixture
def page(svc):
    with chromium_page() as (pg, errors):
        pg.goto(svc.base_url + "/")
        pg.wait_for_function(FORM_READY)
        pg.posts = []
        pg.on("request", lambda r: pg.posts.append(r.post_data_json) if r.method == "POST" and r.url.endswith("/api/v1/jobs") else None)
        yield pg
        assert not errors


def _retype(page, selector: str, text: str, backspaces: int = 8) -> None:
    page.click(selector)
    page.keyboard.press("End")
    for _ in range(backspaces):
        page.keyboard.press("Backspace")
    page.keyboard.type(text)


def _wait_posts(page, n: int) -> None:
    for _ in range(100):
        if len(page.posts) >= n:
            break
        page.wait_for_timeout(100)
    assert len(page.posts) == n


def test_backspace_eight_times_and_15_sends_v_15_cm(page):
    _retype(page, "#wp-start-V", "15")
    assert page.input_value("#wp-start-V") == "15"
    assert page.locator("#wp-start-V-error").inner_text() == ""
    page.click("#submit-task")
    _wait_posts(page, 1)
    sent = normalise_task(page.posts[0])
    wp = to_workplace(sent)
    assert wp["start"]["V_cm"] == pytest.approx(15, abs=1e-6)
    seed = to_workplace(normalise_task(SEED_TASK))
    assert wp["start"]["H_cm"] == pytest.approx(seed["start"]["H_cm"], abs=1e-6)  # the other fields as shown
    assert wp["end"]["V_cm"] == pytest.approx(seed["end"]["V_cm"], abs=1e-6)


@pytest.mark.parametrize("typed, reason_has", [("-20", "above the floor"), ("abc", "not a number"), ("\u221220", "above the floor")])
def test_unusable_v_is_shown_as_typed_with_its_reason_and_not_solved(page, typed, reason_has):
    _retype(page, "#wp-start-V", typed)
    page.click("#field-name")  # focus leaves: the field still shows what was typed
    assert page.input_value("#wp-start-V") == typed
    reason = page.locator("#wp-start-V-error").inner_text()
    assert reason_has in reason and "cm" in reason
    assert page.get_attribute("#wp-start-V", "aria-invalid") == "true"
    page.click("#submit-task")
    page.wait_for_timeout(300)
    assert page.posts == []
    assert "Start V" in page.locator("#submit-blocked").inner_text()
    # fixed: the refusal goes, and the task sent carries the new value
    _retype(page, "#wp-start-V", "20", backspaces=len(typed))
    assert page.locator("#submit-blocked").inner_text() == ""
    page.click("#submit-task")
    _wait_posts(page, 1)
    assert to_workplace(normalise_task(page.posts[0]))["start"]["V_cm"] == pytest.approx(20, abs=1e-6)


def test_minus_30_in_h_stays_minus_30(page):
    _retype(page, "#wp-start-H", "\u221230")
    assert page.input_value("#wp-start-H") == "\u221230"
    _retype(page, "#wp-end-H", "-30", backspaces=5)
    assert page.input_value("#wp-end-H") == "-30"
    assert page.input_value("#wp-start-H") == "\u221230"  # typing elsewhere does not refill it
    assert "0 cm or more" in page.locator("#wp-start-H-error").inner_text()
    page.click("#submit-task")
    page.wait_for_timeout(300)
    assert page.posts == []


def test_every_numeric_field_keeps_what_is_typed(page):
    for sel in ("#field-box\\.mass", "#field-duration", "#field-ergonomics\\.frequency_per_min"):
        _retype(page, sel, "\u22122", backspaces=6)
        assert page.input_value(sel) == "\u22122"
        assert page.locator(sel.replace("field-", "error-")).inner_text() != ""
    page.click("#submit-task")
    page.wait_for_timeout(300)
    assert page.posts == []


def test_api_error_on_model_frame_x_is_shown_on_h_in_cm(svc, page):
    far = copy.deepcopy(SEED_TASK)
    far["start"]["x"] = 5.0
    with httpx.Client(base_url=svc.base_url) as c:
        r = c.post("/api/v1/jobs", json=far)
    assert r.status_code == 422
    problem = r.json()
    assert problem["errors"][0]["field"] == "start.x"
    # the API's own answer to the form's next submit: the field named is the model frame's x in m
    page.route("**/api/v1/jobs", lambda route: route.fulfill(status=422, content_type="application/problem+json", body=json.dumps(problem))
               if route.request.method == "POST" else route.continue_())
    page.click("#submit-task")
    page.wait_for_function("document.getElementById('wp-start-H-error').textContent !== ''")
    msg = page.locator("#wp-start-H-error").inner_text()
    assert msg == "H must be at most 300.0 cm"
    assert page.get_attribute("#wp-start-H", "aria-invalid") == "true"
    assert page.evaluate("document.activeElement.id") == "wp-start-H"
    assert page.evaluate("document.getElementById('advanced-frame').open") is False
