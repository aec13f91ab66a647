"""`liftsim calibrate`: the fit on stdout or a file, one progress line per evaluation, exit codes."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

MILLARD = Path(__file__).resolve().parents[2] / "bench" / "data" / "millard2017"


def _run(*args):
    return subprocess.run([sys.executable, "-m", "liftsim.cli", "calibrate", *args], capture_output=True, text=True,
                          timeout=600)


@pytest.mark.slow
def test_cli_calibrate_writes_the_fit_and_reports_progress(tmp_path):
    out = tmp_path / "fit.json"
    r = _run(str(MILLARD / "stoop1.json"), "--max-evals", "3", "-o", str(out))
    assert r.returncode == 0, r.stderr
    fit = json.loads(out.read_text())["fit"]
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("evaluation ")]
    assert len(lines) == fit["evaluations"] == len(fit["history"])
    assert lines[0].startswith(f"evaluation 1/3  loss {fit['history'][0]['loss_deg']:.2f}°  best ")
    assert lines[-1].split("best ")[1].startswith(f"{fit['loss_deg']:.2f}°  failed: -")
    assert "s left" in lines[-1]
    assert fit["fitted_on"] == ["stoop1"] and fit["failures"]["failed_at_best"] == {}


def test_cli_calibrate_unreadable_file_exits_2(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    r = _run(str(bad))
    assert r.returncode == 2 and "cannot read" in r.stderr and "bad.json" in r.stderr
