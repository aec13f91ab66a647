"""C3D files whose header declares more than they hold, written with the `c3d` package."""

from __future__ import annotations

import io

import numpy as np


def hostile_c3d(declared_frames: int = 1_500_000, markers: int = 0, held_frames: int = 3) -> bytes:
    """`held_frames` frames of `markers` markers, whose TRIAL:ACTUAL_END_FIELD (and POINT:USED = markers)
    declare `declared_frames`: about 2.5 kB for the defaults."""
    import c3d

    class Lying(c3d.Writer):
        def _set_last_frame(self, frame):
            super()._set_last_frame(declared_frames)

    w = Lying(point_rate=100.0)
    if markers:
        w.set_point_labels([f"M{i}" for i in range(markers)])
    frame = (np.zeros((markers, 5), np.float32), np.zeros((0, 0), np.float32))
    w._frames.extend([frame] * held_frames)  # add_frames cannot take frames of zero markers
    buf = io.BytesIO()
    w.write(buf)
    return buf.getvalue()
