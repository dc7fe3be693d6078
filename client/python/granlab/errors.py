"""What went wrong, as the server said it: a problem+json reply becomes an ApiError (a subclass
per status) carrying its title, detail and the offending fields."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Type


class GranlabError(Exception):
    """Every error this package raises."""


class ConnectionFailed(GranlabError):
    """The server could not be reached; the message names the address."""

    def __init__(self, address: str, reason: str) -> None:
        super().__init__(f"no granlabd at {address} ({reason}): start one with `granlabd`, or "
                         "give Client(server=...) / GRANLAB_SERVER a running one")
        self.address = address


class InvalidArgument(GranlabError, ValueError):
    """An argument refused before any request was sent: names it, its value and what is allowed."""

    def __init__(self, name: str, value: Any, allowed: str) -> None:
        super().__init__(f"{name}: got {value!r}; allowed: {allowed}")
        self.name, self.value, self.allowed = name, value, allowed


@dataclass(frozen=True)
class FieldProblem:
    """One bad field of a refused request (the problem's `errors` entries)."""
    path: str
    value: str
    allowed: str
    message: str


class ApiError(GranlabError):
    """A reply with an error status. `status`, `title`, `detail` as the server sent them;
    `errors` lists the offending fields of a refused input."""

    def __init__(self, status: int, title: str, detail: str,
                 errors: Optional[List[FieldProblem]] = None, type_: str = "") -> None:
        self.status, self.title, self.detail, self.type = status, title, detail, type_
        self.errors = errors or []
        text = f"HTTP {status} {title}: {detail}"
        for e in self.errors:
            line = f"{e.path or 'input'}: got {e.value}; allowed: {e.allowed}"
            if line not in detail:
                text += "\n  " + line
        super().__init__(text)

    @property
    def field(self) -> Optional[str]:
        """The first offending field's path, if the server named one."""
        return self.errors[0].path if self.errors else None


class BadRequest(ApiError): pass  # noqa: E701  400
class Unauthorized(ApiError): pass  # noqa: E701  401: no token, or the wrong one
class Forbidden(ApiError): pass  # noqa: E701  403: the token's role does not allow it
class NotFound(ApiError): pass  # noqa: E701  404: no such job or run
class Conflict(ApiError): pass  # noqa: E701  409: no result yet, or cancel of an ended job
class Refused(ApiError): pass  # noqa: E701  422: not a valid job; `errors` names the fields
class TooManyRequests(ApiError): pass  # noqa: E701  429: the queue is full
class Unavailable(ApiError): pass  # noqa: E701  503: storage degraded


_BY_STATUS: Dict[int, Type[ApiError]] = {400: BadRequest, 401: Unauthorized, 403: Forbidden,
                                         404: NotFound,
                                         409: Conflict, 422: Refused, 429: TooManyRequests,
                                         503: Unavailable}


def api_error(status: int, body: Any) -> ApiError:
    """The ApiError for a reply: its problem+json when it has one, else its status."""
    cls = _BY_STATUS.get(status, ApiError)
    if not isinstance(body, dict):
        return cls(status, "error", str(body)[:500])
    problems = [FieldProblem(str(e.get("path", "")), str(e.get("value", "")),
                             str(e.get("allowed", "")), str(e.get("message", "")))
                for e in body.get("errors", []) if isinstance(e, dict)]
    return cls(status, str(body.get("title", "error")), str(body.get("detail", "")), problems,
               str(body.get("type", "")))
