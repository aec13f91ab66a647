"""The form's surfaces (frontend/src/views/form_surfaces.ts) in Chromium: measured surfaces typed
in cm are the task's `surfaces` in m, the schematic draws them, and the API's 422 for a box that
does not rest on its bench is shown next to the bench's field."""

from __future__ import annotations

import pytest

from _live import chromium_page, live_service
from liftsim.problem.task import normalise_task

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


def _bench(page, top_cm: str, edge_cm: str) -> None:
    page.select_option("#field-surfaces", "measured")
    page.select_option("#field-surfaces\\.end\\.kind", "bench")
    page.fill("#field-surfaces\\.end\\.top_m", top_cm)
    page.fill("#field-surfaces\\.end\\.edge_m", edge_cm)


def test_measured_surfaces_in_cm_are_the_task_and_drawn(page):
    assert normalise_task(page.evaluate("window.__liftsim.formTask()"))["surfaces"] == "derived"
    assert page.is_hidden("#surfaces-measured")
    # the seed task's end box: bottom at 1.37 − 0.1825 m above the ankle, i.e. its wrist height
    _bench(page, "125", "40")
    task = normalise_task(page.evaluate("window.__liftsim.formTask()"))
    assert task["surfaces"] == {"start": None, "end": {"kind": "bench", "top_m": 1.25, "edge_m": 0.4, "thickness_m": 0.03}}
    assert page.is_hidden("#field-surfaces\\.end\\.thickness_m")  # a bench has no board
    assert page.locator('#schematic [data-surface="end:bench"] rect').count() == 1
    assert "bench 125 cm, edge 40 cm" in page.inner_text("#schematic")


def test_a_box_that_does_not_rest_is_shown_next_to_the_field(page):
    _bench(page, "60", "40")
    page.click("#submit-task")
    err = page.locator("#error-surfaces\\.end\\.top_m")
    err.wait_for(state="visible")
    page.wait_for_function("document.getElementById('error-surfaces.end.top_m').textContent.length > 0")
    assert "does not rest on the bench" in err.inner_text()
