"""Figures that change with the model are produced by bench/ scripts into docs/figures/ and linked,
not copied by hand: every link to a figures file resolves, every figures file names the bench
script that wrote it, and the docs made of generated figures carry none of their own."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
# Every doc (and the README) is generated-only: its figures that change with the model live in
# docs/figures/, and a decimal with a unit in its own text is a copy. What a doc may carry is
# listed here: the constants of its sources (tables, published limits), the model's settings and
# geometry, and its tests' tolerances, none of which change with the model's results. A figure
# added to a doc fails the test until it is either written by a bench script or listed here as
# a constant.
CONSTANTS: dict[str, tuple[str, ...]] = {
    "api.md": ("0.2 s", "100 kB", "0.3 s", "1.2 s", "0.5 s", "180°", "0.01°", "30°", "5°", "0.25 s"),
    "benchmarks.md": ("150 ms", "100 ms", "300 ms", "20 ms", "1 MB", "2 kB", "500 ms"),
    "body.md": ("101.97 kg", "40°", "20°", "6°", "150°", "120°", "30°", "72°", "143°", "1.569×"),
    "calibration.md": ("90°", "0.05°", "1°"),
    "capacity.md": ("80°", "15°", "60°", "90°", "4.6°", "75 %", "50 %", "25 %", "0.05°"),
    "contract.md": ("90°", "180°"),
    "deploy.md": ("0.25 s", "100 ms"),
    "ergonomics.md": ("1.2 s", "2.54 cm", "0.4536 kg", "5 %", "4.6 %", "515.5 mm", "18.0 %", "145.7 mm", "11.17 %", "61.15 %", "63.8 %", "20.4 %", "8.0 %", "30 %", "81.68 kg", "99 %", "100 %", "1 %", "80 %"),
    "frontend.md": ("0°", "5.0 kg", "51 kB", "22 kB", "10 %", "85 %", "0.5×", "150 ms", "0.1 s", "80 %", "99 %"),
    "limits.md": ("50 ms", "200 ms", "100 ms", "500 ms"),
    "measurements.md": ("90°", "600°", "100 kN", "2.5 kB", "4°", "12°", "0.1°", "5°", "8°", "0.2 s"),
    "model.md": ("90°", "180°", "101.97 kg", "6.6 cm", "5.2 cm", "20.7 cm", "3.1 cm", "1.1 mm", "2.0 s"),
    "objective-fit.md": ("90°", "1.5×", "0.5°", "49°", "86°"),
    "objective.md": ("1 %", "16 %", "1.5 s"),
    "overview.md": ("6.6 cm", "90°", "180°", "5.2 cm", "20.7 cm", "1.569×"),
    "postures.md": ("3°", "2.2 cm", "5°", "4.5 cm", "1.2 s", "10 ms", "4°", "8°", "30 %", "70°"),
    "solving.md": ("90°", "0.5°", "2°", "0.1 %"),
    "transcriptions.md": ("2 %", "1°", "0.2 %", "0.05°", "0.5 mm", "0.01 mm"),
    "verification.md": ("90°", "180°", "0.2 s", "0.1 N·m", "2 %", "0.01 N", "4°", "0.1 mm", "0.5 N·m", "95 %", "0.8 s", "2.74 %", "2.9 %"),
    "workplace.md": ("1.5°", "1.5×", "2.0 s", "0.5 kg", "0.1 s"),
}
GENERATED_ONLY = sorted([p.name for p in DOCS.glob("*.md")]) + ["../README.md"]
FIGURE = re.compile(r"\b\d+\.\d+ ?(?:°|cm|mm|s|N|%|kg|N·m)(?=[\s,.;)]|$)|\b\d+ ?(?:°|%)(?=[\s,.;)]|$)"
                    r"|\b\d+(?:\.\d+)? ?(?:ms|kN|kB|MB)(?=[\s,.;)]|$)|\b\d+\.\d+×")


def test_every_figures_link_resolves():
    links = [(doc.name, m) for doc in DOCS.glob("*.md") for m in re.findall(r"\]\((figures/[^)#]+)\)", doc.read_text())]
    assert links
    missing = [(d, m) for d, m in links if not (DOCS / m).is_file()]
    assert missing == []


def test_every_figures_file_names_the_bench_script_that_made_it():
    for f in sorted((DOCS / "figures").glob("*.md")):
        made = re.search(r"^Made by `bench/([\w]+\.py)", f.read_text(), re.M)
        assert made, f.name
        assert (ROOT / "bench" / made[1]).is_file(), (f.name, made[1])


def own_figures(name: str, text: str) -> list[str]:
    """The figures of a doc's text that are not constants listed for it."""
    return [f for f in FIGURE.findall(text) if f not in CONSTANTS.get(name, ())]


def test_generated_only_docs_carry_no_figures_of_their_own():
    assert len(GENERATED_ONLY) > 20
    for name in GENERATED_ONLY:
        assert own_figures(name, (DOCS / name).read_text()) == [], name


def test_a_figure_pasted_into_a_doc_is_caught_and_a_listed_constant_is_not():
    text = (DOCS / "capacity.md").read_text()
    assert own_figures("capacity.md", text + "\nHeld out: 7.73° mean, 32 % of women.\n") == ["7.73°", "32 %"]
    assert own_figures("capacity.md", "below 75 % a caution") == []
    assert own_figures("benchmarks.md", "below 75 % a caution") == ["75 %"]


def test_every_constant_listed_is_in_its_doc():
    for name, constants in CONSTANTS.items():
        assert isinstance(constants, tuple), name
        found = set(FIGURE.findall((DOCS / name).read_text()))
        assert [c for c in constants if c not in found] == [], name


def test_the_figure_pattern_catches_a_copied_figure():
    assert FIGURE.findall("mean 4.4 deg, 9.4° and 12 % and 0.57 cm.") == ["9.4°", "12 %", "0.57 cm"]
    assert FIGURE.findall("p99 106 ms, 4.4 kN, 43.4 kB and 1.07× the limit") == ["106 ms", "4.4 kN", "43.4 kB", "1.07×"]
    assert FIGURE.findall("seed eq. (13), Table 5, 2026-12-22") == []
