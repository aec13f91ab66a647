"""Errors the engine raises; the API, the worker and the CLI catch them by these names."""

from __future__ import annotations


class TaskUnreachable(ValueError):
    """A wrist target the arm chain cannot reach; raised before any solve.

    `field` names the task field ("start", "end", or e.g. "postures.start.knee"); `fields`
    every field involved when several disagree (it starts with `field`); the message names the
    point and its distance against the reach."""

    def __init__(self, field: str, message: str, fields: tuple[str, ...] = ()):
        super().__init__(message)
        self.field = field
        self.fields = fields or (field,)
        self.message = message


class SolveFailed(RuntimeError):
    """The solver did not converge; `result` is the full result dict (solver.success False)."""

    def __init__(self, reason: str, result: dict | None = None):
        super().__init__(reason)
        self.reason = reason
        self.result = result
