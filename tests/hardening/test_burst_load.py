"""One user's burst of heavy requests on a live service (bench/bench_burst.py, a smaller burst):
no 5xx, and /health and another user's GET /jobs keep answering 200 throughout. The latencies
are printed, not asserted (their targets are bench/bench_burst.py's, on a quiet machine)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_a_burst_of_one_user_gives_no_5xx_and_leaves_health_and_others_answering(tmp_path) -> None:
    out = subprocess.run([sys.executable, str(ROOT / "bench" / "bench_burst.py"), "--data", "60",
                          "--feasibility", "40", "--samples", "3200", "--figures-out", str(tmp_path / "burst.md")],
                         capture_output=True, text=True, timeout=600, cwd=ROOT)
    print(out.stdout)
    assert out.returncode == 0, out.stderr[-3000:]
    result = json.loads(next(line for line in out.stdout.splitlines() if line.startswith("RESULT "))[7:])
    assert result["n_5xx"] == 0, result
    burst = result["burst"]
    assert sum(burst.values()) == 100 and set(burst) <= {"data 200", "data 429", "feasibility 200", "feasibility 429"}
    assert burst.get("data 200", 0) + burst.get("feasibility 200", 0) >= 1  # the per-user limit lets some through
    assert set(result["health_codes"]) == {"200"} and result["health_codes"]["200"] > 0, result
    assert set(result["other_codes"]) == {"200"} and result["other_codes"]["200"] > 0, result
    assert (tmp_path / "burst.md").read_text().startswith("# ")  # its figures went there, not into docs/figures
