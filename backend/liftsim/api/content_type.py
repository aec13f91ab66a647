"""415 for a body sent as a media type the route does not read (RFC 9110 §15.5.16).

A request without Content-Type is read as the route's own type (curl's `--data-binary` and the
tests send none); a multipart form or an XML document is refused rather than misread.
"""

from __future__ import annotations

from fastapi import Request

from liftsim.api.errors import ProblemError

JSON_TYPES = ("application/json",)
UPLOAD_TYPES = ("application/json", "text/csv", "text/plain", "application/octet-stream")


def media_type(request: Request) -> str:
    return request.headers.get("content-type", "").split(";", 1)[0].strip().lower()


def require_media_type(request: Request, accepted: tuple[str, ...]) -> None:
    got = media_type(request)
    if got and got not in accepted and not (got.endswith("+json") and "application/json" in accepted):
        raise ProblemError(415, f"Content-Type {got} is not read here; send one of {', '.join(accepted)}",
                           headers={"Accept-Post": ", ".join(accepted)})


def json_body(request: Request) -> None:
    """Dependency of routes whose body is JSON."""
    require_media_type(request, JSON_TYPES)
