"""The sweep and compare tables in Chromium: labelled headings with units, rounded cells and
verdict colours, all from GET /api/v1/columns (liftsim.export.columns).

A real `liftsim serve` (no worker) serves the UI and /columns; the sweep and compare bodies are
answered by the page's request routing with rows of the shape the API returns (their numbers
chosen to fall in each verdict band), so no lift is solved here. Cells are compared with the
backend's own `display` and `level`, so the browser's formatter and the report's cannot drift."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from _live import chromium_page, live_service
from analysis.synthetic import make_result, squat_lift
from liftsim.analysis.compare import compare
from liftsim.export.columns import display, heading, level

pytestmark = [pytest.mark.slow, pytest.mark.e2e]

REPO = Path(__file__).resolve().parents[2]
SWEEP_ID = "00000000-0000-4000-8000-000000000001"
# (box.mass, end.y) -> LI, peak compression, min margin, peak torque ratio: one row per band
BANDS = {(5.0, 1.0): (0.83, 2987.4, 0.0412, 0.612), (5.0, 1.37): (1.537, 4012.6, 0.0153, 0.873),
         (15.0, 1.0): (3.0, 6400.0, 0.00004, 0.9849), (15.0, 1.37): (3.204, 7345.5, -0.0123, 1.0312)}


def _sweep_body() -> dict:
    rows = [{"index": i, "point": {"box.mass": m, "end.y": y}, "job_id": f"job-{i}", "status": "succeeded",
             "LI": li, "peak_compression_N": c, "min_margin_m": mm, "peak_torque_ratio": r, "success": True,
             "objective": 1234.5678 + i, "error": None}
            for i, ((m, y), (li, c, mm, r)) in enumerate(BANDS.items())]
    return {"id": SWEEP_ID, "name": "bands", "axes": [{"path": "box.mass", "values": [5.0, 15.0]},
                                                      {"path": "end.y", "values": [1.0, 1.37]}],
            "n_points": 4, "counts": {"succeeded": 4}, "progress": 1.0, "status": "finished", "rows": rows}


@pytest.fixture(scope="module")
def svc():
    if not (REPO / "frontend" / "dist" / "index.html").is_file():
        pytest.fail("frontend/dist is missing: run `make setup` (cd frontend && npm ci && npm run build)")
    with live_service(n_workers=0) as s:
        yield s


@pytest.fixture
def page(svc):
    with chromium_page() as (pg, errors):
        pg.errors = errors
        yield pg


def _table(page, selector: str) -> dict:
    return page.evaluate("""sel => { const t = document.querySelector(sel);
        return { heads: [...t.querySelectorAll('thead th')].map(th => [th.dataset.key, th.textContent]),
                 rows: [...t.querySelectorAll('tbody tr')].map(tr => [...tr.querySelectorAll('td')].map(td =>
                     [td.dataset.key, td.textContent, [...td.classList].filter(c => ['ok', 'warn', 'high', 'bad'].includes(c))]))}; }""",
                         selector)


def _check(table: dict, rows: list[dict]) -> None:
    for tr, row in zip(table["rows"], rows, strict=True):
        for key, text, classes in tr:
            if key in ("job_id", "status", "label") or key in row.get("point", {}):
                continue  # the axes are in workplace terms (tested below)
            value = row["point"][key] if key in row.get("point", {}) else row.get(key)
            assert text == display(key, value), (key, value, text)
            assert classes == ([level(key, value)] if level(key, value) else []), (key, value, classes)


def test_sweep_table_and_heat_map_show_labels_units_and_verdict_colours(svc, page):
    body = _sweep_body()
    page.route(f"**/api/v1/sweeps/{SWEEP_ID}", lambda route: route.fulfill(
        status=200, content_type="application/json", body=json.dumps(body)))
    page.goto(svc.base_url + f"/#/sweep/{SWEEP_ID}")
    page.wait_for_function("document.body.dataset.sweepReady")
    table = _table(page, "#sweep-table")
    heads = dict(table["heads"])
    assert heads["peak_compression_N"] == "Peak L5/S1 compression (N)"
    # the seed TMA (a reading of the model, not of the lift) in the table behind "details"
    model = _table(page, "#sweep-model-table")
    assert "min_margin_m" not in heads and dict(model["heads"])["min_margin_m"] == "Seed TMA: body without the box, to heel or toe (cm)"
    _check(model, body["rows"])
    assert heads["peak_torque_ratio"] == "Strength used, worst joint (% of its limit)"
    # the axes in workplace terms: End V above the floor (the seed body's ankle is 6.63 cm up)
    assert heads["end.y"] == "End V (cm above the floor)" and heads["box.mass"] == "Box mass (kg)"
    assert heads["LI"] == "NIOSH lifting index"
    for key, _ in table["heads"]:
        if key not in ("box.mass", "end.y"):
            assert dict(table["heads"])[key] == heading(key), key
    _check(table, body["rows"])
    cells = {(r[0][1], r[1][1]): {k: (t, c) for k, t, c in r} for r in table["rows"]}
    # one row per band: LI 1 and 3, compression 3400 and 6400 N (6400 itself is still "warn")
    assert set(cells) == {("5.0", "106.6"), ("5.0", "143.6"), ("15.0", "106.6"), ("15.0", "143.6")}
    assert cells[("5.0", "106.6")]["LI"] == ("0.83", ["ok"])
    assert cells[("5.0", "143.6")]["peak_compression_N"] == ("4010", ["warn"])
    assert cells[("15.0", "106.6")]["LI"] == ("3.00", ["bad"]) and cells[("15.0", "106.6")]["peak_compression_N"] == ("6400", ["warn"])
    assert cells[("15.0", "143.6")]["peak_compression_N"] == ("7350", ["bad"])
    # the seed TMA is not a balance verdict: no colour; a joint over its limit is red
    margins = {(r[0][1], r[1][1]): {k: (t, c) for k, t, c in r} for r in model["rows"]}
    assert margins[("15.0", "143.6")]["min_margin_m"] == ("-1.2", []) and cells[("15.0", "143.6")]["peak_torque_ratio"] == ("103", ["bad"])
    # the colours are visible: a bad cell's background differs from an ok one's
    bg = page.evaluate("""() => { const td = k => [...document.querySelectorAll(`#sweep-table td[data-key="LI"]`)];
        return td().map(e => getComputedStyle(e).backgroundColor); }""")
    assert len(set(bg)) == 3
    # heat map: labelled column chooser and axes, rounded cells (the machine keys stay the values)
    options = page.evaluate("[...document.querySelectorAll('#sweep-column option')].map(o => [o.value, o.textContent])")
    assert ["peak_compression_N", "Peak L5/S1 compression (N)"] in options
    page.select_option("#sweep-column", "peak_compression_N")
    texts = page.evaluate("[...document.querySelectorAll('#sweep-heatmap text')].map(t => t.textContent)")
    assert "Box mass (kg)" in texts and "End V (cm above the floor)" in texts
    assert {"2990", "4010", "6400", "7350", "143.6"} <= set(texts)
    # the heat map's colours are the table's bands
    bands = page.evaluate("[...document.querySelectorAll('#sweep-heatmap rect[data-value]')].filter(r => r.dataset.value !== '').map(r => [Number(r.dataset.value), r.dataset.band])")
    assert sorted(bands) == sorted([v, level("peak_compression_N", v)] for v in (2987.4, 4012.6, 6400.0, 7345.5))
    assert page.evaluate("window.__liftsim.sweep.heat.column") == "peak_compression_N"
    assert page.errors == []


def test_compare_table_shows_labels_units_and_verdict_colours(svc, page):
    results = [make_result(squat_lift, box_mass=m, duration=d) for m, d in ((4.0, 1.4), (25.0, 0.7))]
    body = compare(results, labels=["job-a", "job-b"])
    for row, j in zip(body["rows"], ("job-a", "job-b")):
        row["job_id"] = j
    page.route("**/api/v1/compare?**", lambda route: route.fulfill(
        status=200, content_type="application/json", body=json.dumps(body)))
    page.goto(svc.base_url + "/#/compare/job-a,job-b")
    page.wait_for_function("document.body.dataset.compareReady")
    # one row per reading, one column per result: read it back as one row per result
    table = page.evaluate("""() => { const t = document.querySelector('#compare-table');
        const n = t.querySelectorAll('thead th[data-result]').length;
        return { heads: [...t.querySelectorAll('tbody th[data-key]')].map(th => [th.dataset.key, th.textContent]),
                 rows: [...Array(n).keys()].map(k => [...t.querySelectorAll(`tbody td[data-result="${k}"]`)].map(td =>
                     [td.dataset.key, td.textContent, [...td.classList].filter(c => ['ok', 'warn', 'high', 'bad'].includes(c))])) }; }""")
    heads = dict(table["heads"])
    assert heads["peak_compression_N"] == "Peak L5/S1 compression (N)" and heads["box_mass_kg"] == "Box mass (kg)"
    _check(table, body["rows"])
    levels = {k: c for r in table["rows"] for k, _, c in r if k == "peak_compression_N"}
    assert levels and all(c for c in levels.values())  # compression cells are coloured
    assert page.errors == []
