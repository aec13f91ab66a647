"""A result the collocation grid gave, after the paper transcription found no motion, says so on
its page: the solver details carry the engine's note and what the paper transcription spent
before it (solver.transcription_fallback, paper_iterations; liftsim/continuation.py)."""

from __future__ import annotations

import pytest

from _live import chromium_page, live_service
from solve.test_human_posture import FLOOR_TO_BENCH

pytestmark = [pytest.mark.slow, pytest.mark.e2e]
# the floor-to-bench variant none of whose paper guesses converges (tests/solve/test_balance_constraint.py)
HARD = {**FLOOR_TO_BENCH, "box": {**FLOOR_TO_BENCH["box"], "mass": 16.0}, "end": {**FLOOR_TO_BENCH["end"], "x": 0.70},
        "duration": 1.2}


def test_the_solver_details_say_the_grid_answered_and_what_the_paper_spent():
    with live_service(n_workers=1) as svc:
        job_id, result = svc.solved(HARD)
        s = result["solver"]
        assert result["task"]["transcription"]["kind"] == "collocation"
        with chromium_page() as (page, errors):
            page.goto(f"{svc.base_url}/#/jobs/{job_id}")
            page.wait_for_function(f"document.body.dataset.resultReady === '{job_id}'", timeout=120_000)
            page.locator("#solver-details summary").click()
            text = page.inner_text("#summary-fallback")
            assert s["transcription_fallback"]["note"] in text
            assert f"the paper transcription: {s['paper_iterations']} iterations" in text
            assert page.inner_text("#summary-iterations") == str(s["iterations"])
            assert not errors, errors
