"""bench/bench_load.py runs (a tiny configuration) and refuses any address outside 127.0.0.0/8."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_loopback_guard() -> None:
    sys.path.insert(0, str(ROOT / "bench"))
    try:
        from bench_load import _require_loopback
    finally:
        sys.path.remove(str(ROOT / "bench"))
    _require_loopback("http://127.0.0.1:8000")
    _require_loopback("http://127.1.2.3:8000")
    for url in ("http://10.0.0.1:8000", "http://192.168.1.5", "http://8.8.8.8:80"):
        with pytest.raises(SystemExit):
            _require_loopback(url)


@pytest.mark.slow
def test_bench_runs_and_reports_both_routes(tmp_path) -> None:
    out = subprocess.run([sys.executable, str(ROOT / "bench" / "bench_load.py"), "--clients", "3",
                          "--duration-s", "3", "--workers", "1", "--figures-out", str(tmp_path / "load.md")], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-3000:]
    for route in ("POST /jobs", "GET /jobs/{id}"):
        row = re.search(rf"^{re.escape(route)}\s+(\d+)\s+[\d.]+\s+[\d.]+\s+[\d.]+\s+[\d.]+\s+(\d+)$", out.stdout, re.M)
        assert row, out.stdout
        assert int(row.group(1)) > 0 and int(row.group(2)) == 0, row.group(0)
    assert "errors 0" in out.stdout
    assert (tmp_path / "load.md").read_text().startswith("# ")  # its figures went there, not into docs/figures
