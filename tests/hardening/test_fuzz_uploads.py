"""Schemathesis over the measurement, compare, scene and sweep routes, with upload bodies drawn
by Hypothesis as C3D, TRC and CSV files whose headers declare anything (frame counts to 2³²,
no markers, unknown metadata keys, any column names): no 5xx, and every answer as documented."""

from __future__ import annotations

import io
import json
import secrets
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st
from schemathesis.checks import positive_data_acceptance
from schemathesis.config._auth import OpenAPIAuthConfig

from liftsim.api.app import create_app
from liftsim.db.migrate import upgrade
from liftsim.measure.format import _SCALARS
from liftsim.settings import Settings

pytestmark = pytest.mark.slow
KEY = "fuzz-upload-key-0123456789"
_DB_DIR = Path(tempfile.gettempdir()) / f"liftsim-fuzz-uploads-{secrets.token_hex(6)}"
_DB_URL = f"sqlite:///{_DB_DIR / 'liftsim.db'}"
APP = create_app(Settings(_env_file=None, database_url=_DB_URL, api_keys=f"fuzzer:{KEY}", frontend_dist="/nonexistent",
                          upload_parse_timeout_s=5), static=False)

_NUMBER = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), st.sampled_from(["", "1e308", "-0", "x"]))
_COLUMNS = st.sampled_from(["t_s", "wrist_x_m", "wrist_y_m", "ankle_x_m", "ankle_y_m", "knee_x_m", "knee_y_m", "hip_x_m",
                            "hip_y_m", "shoulder_x_m", "shoulder_y_m", "elbow_x_m", "elbow_y_m", "trunk_angle_deg",
                            "knee_deg", "box_com_x_m", "box_com_y_m", "grf_y_N", "cop_x_m", "ref:L5S1", "unknown"])


@st.composite
def c3d_files(draw) -> bytes:
    """A C3D written by the `c3d` package whose TRIAL:ACTUAL_END_FIELD declares any frame count,
    and whose bytes may then be overwritten here and there."""
    import c3d

    declared = draw(st.integers(0, 2**32 - 1))
    markers = draw(st.integers(0, 4))

    class Declaring(c3d.Writer):
        def _set_last_frame(self, frame):
            super()._set_last_frame(declared)

    w = Declaring(point_rate=draw(st.sampled_from([100.0, 1e-3, 1e30])))
    if markers:
        w.set_point_labels([draw(st.text(max_size=4)).encode("ascii", "replace").decode() or f"M{i}" for i in range(markers)])
    w._frames.extend([(np.full((markers, 5), draw(st.floats(-1e6, 1e6, width=32)), np.float32),
                       np.zeros((0, 0), np.float32))] * draw(st.integers(1, 4)))
    buf = io.BytesIO()
    w.write(buf)
    data = bytearray(buf.getvalue())
    for pos, byte in draw(st.lists(st.tuples(st.integers(0, len(data) - 1), st.integers(0, 255)), max_size=3)):
        data[pos] = byte
    return bytes(data)


@st.composite
def trc_files(draw) -> bytes:
    keys = ["DataRate", "CameraRate", "NumFrames", "NumMarkers", "Units", "OrigDataRate"]
    vals = [draw(st.one_of(_NUMBER, st.sampled_from(["mm", "m", "furlong"]))) for _ in keys]
    names = draw(st.lists(st.sampled_from(["LASI", "RASI", "RKNE", "RANK", "RSHO", "RELB", "RWRI", "BOX"]), max_size=6))
    rows = ["\t".join([str(i), str(i / 100)] + [draw(_NUMBER) for _ in range(3 * len(names))]) for i in range(draw(st.integers(0, 5)))]
    text = "\n".join([draw(st.sampled_from(["PathFileType\t4\t(X/Y/Z)\tx.trc", "PathFileType", "nonsense"])),
                      "\t".join(keys), "\t".join(vals), "Frame#\tTime\t" + "\t\t\t".join(names), "\t\tX1\tY1\tZ1", ""] + rows)
    return text.encode()


@st.composite
def csv_files(draw) -> bytes:
    meta = [f"# {draw(st.one_of(st.sampled_from(_SCALARS + ('format',)), st.text(max_size=8)))}: "
            f"{draw(st.one_of(_NUMBER, st.text(max_size=12).map(json.dumps), st.text(max_size=6)))}"
            for _ in range(draw(st.integers(0, 4)))]
    header = draw(st.lists(_COLUMNS, min_size=1, max_size=8))
    rows = [",".join(draw(_NUMBER) for _ in header) for _ in range(draw(st.integers(0, 6)))]
    return "\n".join(meta + [",".join(header)] + rows).encode()


schemathesis.openapi.media_type("application/octet-stream", st.one_of(c3d_files(), trc_files()))
schemathesis.openapi.media_type("text/csv", csv_files())
schemathesis.openapi.media_type("text/plain", st.one_of(trc_files(), csv_files()))


@schemathesis.serializer("text/csv", "text/plain")
def _text_body(ctx, value):
    """A text body as it is; any other value schemathesis makes for these media types (its
    examples and negative data are drawn from the JSON schema too, e.g. [null, null]) as its
    JSON text, which the API must refuse with a 4xx like any unreadable file. The requests
    transport cannot send a list of non-pairs as a body at all."""
    if isinstance(value, bytes):
        return value
    return (value if isinstance(value, str) else json.dumps(value)).encode()

schema = schemathesis.openapi.from_asgi("/api/v1/openapi.json", APP).include(
    path_regex=r"^/api/v1/(measurements|sweeps|jobs/\{job_id\}/(compare-scene|scene))")
schema.config.auth.openapi = OpenAPIAuthConfig(schemes={"APIKeyHeader": {"api_key": KEY}})


@pytest.fixture(scope="module", autouse=True)
def _database():
    from liftsim.api.parsing import warm_up

    _DB_DIR.mkdir()
    upgrade(_DB_URL)
    warm_up(APP.state.settings, wait=True)  # the parser processes' start is not a request's time
    yield
    from liftsim.db.engine import dispose_engines

    dispose_engines()
    shutil.rmtree(_DB_DIR, ignore_errors=True)


def test_the_c3d_generator_draws_files_the_reader_opens():
    """Not noise: the C3D reader opens some of the drawn files, so the route's refusals come from
    their declared sizes, not from a header it cannot read."""
    import c3d
    from hypothesis import given

    opened = []

    @given(c3d_files())
    @settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    def draw(blob):
        try:
            c3d.Reader(io.BytesIO(blob))
            opened.append(True)
        except Exception:
            opened.append(False)

    draw()
    assert any(opened)


@schema.parametrize()
@settings(max_examples=6, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.function_scoped_fixture])
def test_upload_compare_scene_and_sweep_routes_never_answer_5xx(case) -> None:
    response = case.call_and_validate(excluded_checks=[positive_data_acceptance])
    assert response.status_code < 500, response.text
