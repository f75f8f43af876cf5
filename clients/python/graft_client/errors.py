"""The server's one error shape, {"error": {code, type, message, details}}, as exceptions.

Every error is a GraftError; its class says what went wrong, by HTTP status:

    GraftError
    ├── TransportError          no HTTP reply (refused, reset, timed out), or one without the shape
    ├── BadRequestError         400 (UnprocessableError: 422)
    ├── AuthenticationError     401
    ├── PermissionDeniedError   403
    ├── NotFoundError           404
    ├── ConflictError           409 (PreconditionFailedError: 412)
    ├── PayloadTooLargeError    413
    ├── RateLimitError          429 (the model gate is full; retried after Retry-After first)
    ├── ServerError             500
    ├── UpstreamError           502 (UpstreamTimeoutError: 504) the model server failed
    └── UnavailableError        503 (scenes loading; retried after Retry-After first)
"""

from __future__ import annotations

import json
from typing import Any, Dict, Mapping, Optional

Json = Dict[str, Any]


class GraftError(Exception):
    """`status` is the HTTP status (0 without a reply), `type` and `message` the error's, `details`
    its structured extras (`details["field"]`: the JSON pointer of a refused value), `request_id`
    the reply's X-Request-Id (the server's log line and the model call carry it too), and
    `retry_after` the seconds a 429 or 503 asked to wait, if any."""

    def __init__(self, status: int, type: str, message: str, details: Optional[Json] = None,
                 retry_after: Optional[float] = None, request_id: Optional[str] = None) -> None:
        super().__init__(f"{status} {type}: {message}" + (f" (request {request_id})" if request_id else ""))
        self.status = status
        self.code = status
        self.type = type
        self.message = message
        self.details: Json = details or {}
        self.retry_after = retry_after
        self.request_id = request_id


class TransportError(GraftError):
    pass


class BadRequestError(GraftError):
    pass


class UnprocessableError(BadRequestError):
    pass


class AuthenticationError(GraftError):
    pass


class PermissionDeniedError(GraftError):
    pass


class NotFoundError(GraftError):
    pass


class ConflictError(GraftError):
    pass


class PreconditionFailedError(ConflictError):
    pass


class PayloadTooLargeError(GraftError):
    pass


class RateLimitError(GraftError):
    pass


class ServerError(GraftError):
    pass


class UpstreamError(GraftError):
    pass


class UpstreamTimeoutError(UpstreamError):
    pass


class UnavailableError(GraftError):
    pass


_BY_STATUS = {400: BadRequestError, 401: AuthenticationError, 403: PermissionDeniedError, 404: NotFoundError,
              409: ConflictError, 412: PreconditionFailedError, 413: PayloadTooLargeError,
              422: UnprocessableError, 429: RateLimitError, 500: ServerError, 502: UpstreamError,
              503: UnavailableError, 504: UpstreamTimeoutError}


def retry_after(headers: Mapping[str, str]) -> Optional[float]:
    """Retry-After in seconds; None when absent or an HTTP date."""
    value = headers.get("Retry-After")
    try:
        return max(0.0, float(value)) if value is not None else None
    except ValueError:
        return None


def error_from(status: int, body: bytes, headers: Mapping[str, str]) -> GraftError:
    """The exception for an error reply; one without the error shape (a proxy's page) is a
    TransportError carrying the start of the body."""
    wait, request_id = retry_after(headers), headers.get("X-Request-Id")
    try:
        error = json.loads(body.decode("utf-8"))["error"]
        kind = _BY_STATUS.get(status, ServerError if status >= 500 else BadRequestError)
        return kind(status, str(error.get("type", "")), str(error.get("message", "")), error.get("details") or {},
                    wait, request_id)
    except (ValueError, KeyError, TypeError, AttributeError, UnicodeDecodeError):
        text = body.decode("utf-8", "replace")[:200]
        return TransportError(status, "transport_error", f"HTTP {status} without the error shape: {text!r}", {},
                              wait, request_id)
