"""Pydantic validation errors as `[{field, message}]` naming the input's own dotted paths.

One formatter for every input LiftSim validates: the API's request bodies (api/errors.py answers
them as 422 problem documents) and sweep specs (sweep/spec.py, also used by `liftsim sweep`).
`error_text` is the same as one line, for the texts that carry a refusal elsewhere: a job's
`error` (worker/child.py), a measurement's `task_error`, the CLI's stderr.
"""

from __future__ import annotations

from typing import Any, Iterable

from pydantic import ValidationError


def field_path(loc: Iterable[Any], body: Any) -> str:
    """Dotted input path from a pydantic `loc`, dropping union-member tags that aren't in the input
    (loc ('body','subject','ScaledSubject','stature_m') on input {"subject": {...}} -> 'subject.stature_m')."""
    parts = list(loc)
    if parts and parts[0] in ("query", "header", "path", "cookie"):
        return ".".join(str(p) for p in parts[1:]) or str(parts[0])
    if parts and parts[0] == "body":
        parts = parts[1:]
    out: list[str] = []
    node = body
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, dict) and isinstance(part, str) and part in node:
            out.append(part)
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            out.append(str(part))
            node = node[part]
        elif last and isinstance(node, dict) and isinstance(part, str) and not _is_tag(part):
            out.append(part)  # a missing or forbidden key
        # else: a union tag (e.g. "function-after[...]", "literal['seed']"): not part of the input
    return ".".join(out) or "body"


def _is_tag(part: str) -> bool:
    return "[" in part or part[:1].isupper()


def _union_branch(loc: list[Any], body: Any) -> tuple[tuple, str | None, bool]:
    """(input prefix before the first union tag, that tag, whether the error is AT the prefix)."""
    parts = loc[1:] if loc and loc[0] == "body" else loc
    node = body
    for i, part in enumerate(parts):
        if isinstance(node, dict) and isinstance(part, str) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        elif isinstance(part, str) and _is_tag(part):
            return tuple(parts[:i]), part, i == len(parts) - 1
        else:
            break
    return tuple(parts), None, False


def validation_errors(errors: Iterable[dict[str, Any]], body: Any) -> list[dict[str, str]]:
    """[{field, message}] with one entry per input field. For a union (e.g. `subject`: "seed" or a
    scaled or an explicit subject) only the branch that fits the input best is reported."""
    errors = list(errors)
    branches: dict[tuple, dict[str, list[bool]]] = {}
    for err in errors:
        prefix, tag, at_prefix = _union_branch(list(err.get("loc", ())), body)
        if tag is not None:
            branches.setdefault(prefix, {}).setdefault(tag, []).append(at_prefix)
    keep: dict[tuple, set[str]] = {}
    for prefix, tags in branches.items():
        # a branch whose only complaint is the input's type doesn't fit; among the rest, fewest errors wins
        fitting = {t: v for t, v in tags.items() if not (len(v) == 1 and v[0])}
        if fitting:
            best = min(len(v) for v in fitting.values())
            keep[prefix] = {t for t, v in fitting.items() if len(v) == best}
        else:
            keep[prefix] = set(tags)
    seen: dict[str, list[str]] = {}
    for err in errors:
        prefix, tag, _ = _union_branch(list(err.get("loc", ())), body)
        if tag is not None and tag not in keep.get(prefix, {tag}):
            continue
        path = field_path(err.get("loc", ()), body)
        if err.get("type") in ("union_tag_invalid", "union_tag_not_found"):  # name the discriminator itself
            tag = str((err.get("ctx") or {}).get("discriminator", "")).strip("'\"")
            if tag:
                path = tag if path == "body" else f"{path}.{tag}"
        msg = str(err.get("msg", "invalid"))
        if msg not in seen.setdefault(path, []):
            seen[path].append(msg)
    return [{"field": f, "message": "; ".join(m)} for f, m in seen.items()]


def error_text(exc: BaseException, body: Any = None, max_chars: int = 500) -> str:
    """One line naming each bad field and why ("duration: Input should be greater than or equal to
    0.3; start.x: ...") for a pydantic ValidationError, with the paths `validation_errors` gives
    when `body` (the validated input) is known, else pydantic's locations without union tags.
    Any other error: its own text. Whitespace runs (pydantic's line breaks) become one space."""
    if isinstance(exc, ValidationError):
        if body is not None:
            errors = validation_errors(exc.errors(), body)
        else:
            errors = [{"field": ".".join(str(p) for p in e.get("loc", ()) if not (isinstance(p, str) and _is_tag(p))) or "body",
                       "message": str(e.get("msg", "invalid"))} for e in exc.errors()]
        text = "; ".join(f"{e['field']}: {e['message']}" for e in errors)
    else:
        text = str(exc) or type(exc).__name__
    return " ".join(text.split())[:max_chars]
