"""Run every benchmark in turn (`make bench`); each prints its own medians and ratios and writes them to
its file under docs/figures/ (docs/benchmarks.md)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BENCHES = ["bench_engine.py", "bench_limits.py", "bench_slsqp.py", "bench_sweep.py", "bench_load.py", "bench_scene.py",
           "validate_measured.py", "bench_calibrate.py"]

if __name__ == "__main__":
    failed = []
    for name in BENCHES:
        print(f"\n===== {name} =====", flush=True)
        if subprocess.run([sys.executable, str(HERE / name), *sys.argv[1:]]).returncode != 0:
            failed.append(name)
    if failed:
        sys.exit(f"benchmarks that failed: {', '.join(failed)}")
