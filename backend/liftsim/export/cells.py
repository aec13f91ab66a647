"""Text that an export writes where a spreadsheet may read it: never the start of a formula.

A spreadsheet that opens a CSV or a tab-separated file (an OpenSim .sto is one), or a table
pasted from the report, evaluates a cell that begins with `=`, `+`, `-` or `@` as a formula, and
tab or carriage return can hide such a start. A user's task name like `=cmd|' /C calc'!A0` would
run on whoever opens the export. Every export writer (export/__init__.py, export/report.py)
passes its text cells through `neutralise`, which prefixes those with a `'`, as OWASP's "CSV
Injection" guidance (https://owasp.org/www-community/attacks/CSV_Injection) recommends. Numbers
are written as numbers and left alone: `-0.5` is a value, not a formula.
"""

from __future__ import annotations

FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def neutralise(text: str) -> str:
    """`text`, with a leading `'` when it begins like a formula."""
    return "'" + text if text.startswith(FORMULA_STARTS) else text
