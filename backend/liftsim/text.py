"""One text rule for every name a user gives (tasks, sweeps, measured lifts), on SQLite and
PostgreSQL alike: no control characters (C0, DEL and C1), except the layout characters a field
allows. PostgreSQL refuses NUL in text, SQLite keeps it; refusing them at the edge with a 422
naming the field gives both databases the same answer."""

from __future__ import annotations

from typing import Annotated

from pydantic import AfterValidator, Field


def no_control(allow: str = "") -> AfterValidator:
    def check(text: str) -> str:
        bad = next((c for c in text if (ord(c) < 32 or 127 <= ord(c) < 160) and c not in allow), None)
        if bad is not None:
            raise ValueError(f"control character U+{ord(bad):04X} is not allowed")
        return text
    return AfterValidator(check)


Name = Annotated[str, Field(max_length=200), no_control()]
