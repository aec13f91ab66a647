"""The import graph runs one way: the API, the queue and the worker's parent process never load
CasADi (only the solver child does), and the analysis/export/scene layers never load the solver."""

import subprocess
import sys

import pytest

PROBE = """
import importlib, json, sys
for name in sys.argv[1:]:
    importlib.import_module(name)
print(json.dumps(sorted(m for m in sys.modules if m == "casadi" or m.startswith("liftsim."))))
"""


def _loaded(*modules: str) -> list[str]:
    out = subprocess.run([sys.executable, "-c", PROBE, *modules], capture_output=True, text=True, timeout=120, check=True)
    import json

    return json.loads(out.stdout)


@pytest.mark.parametrize("modules", [
    ("liftsim.api.app",),
    ("liftsim.db.queue",),
    ("liftsim.worker.main", "liftsim.worker.solver_process", "liftsim.worker.calibration"),
    ("liftsim.calibrate.search", "liftsim.calibrate.trials", "liftsim.api.routes_calibrations"),
    ("liftsim.analysis", "liftsim.analysis.compare", "liftsim.export", "liftsim.scene", "liftsim.sweep"),
    ("liftsim.measure", "liftsim.measure.compare", "liftsim.measure.importers", "liftsim.api.routes_measurements"),
])
def test_no_casadi_outside_the_engine(modules):
    loaded = _loaded(*modules)
    assert "casadi" not in loaded, loaded
    engine = [m for m in loaded if m.split(".")[1] in ("transcription", "solve", "result") or m == "liftsim.sweep.local"]
    assert engine == [], engine


def test_the_probe_sees_casadi_when_the_engine_is_imported():
    assert "casadi" in _loaded("liftsim.solve")  # the check above can fail
