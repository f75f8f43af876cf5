"""Python client for GraFT server (standard library only).

    from graft_client import GraftClient, GraftError
    with GraftClient() as graft:  # $GRAFT_URL and $GRAFT_API_KEY, else http://127.0.0.1:8080
        graft.count("apartment", "chair")["result"]
"""

from .client import BevView, FrameImage, GraftClient
from .errors import (AuthenticationError, BadRequestError, ConflictError, GraftError, NotFoundError,
                     PayloadTooLargeError, PermissionDeniedError, PreconditionFailedError, RateLimitError,
                     ServerError, TransportError, UnavailableError, UnprocessableError, UpstreamError,
                     UpstreamTimeoutError)
from .types import (AnswerResult, Health, Ready, ReloadReport, SceneDeleted, SceneList, SceneSummary,
                    SceneWritten, Timings, ToolReply)

__all__ = ["AnswerResult", "AuthenticationError", "BadRequestError", "BevView", "ConflictError", "FrameImage",
           "GraftClient", "GraftError", "Health", "NotFoundError", "PayloadTooLargeError", "PermissionDeniedError",
           "PreconditionFailedError", "RateLimitError", "Ready", "ReloadReport", "SceneDeleted", "SceneList",
           "SceneSummary", "SceneWritten", "ServerError", "Timings", "ToolReply", "TransportError",
           "UnavailableError", "UnprocessableError", "UpstreamError", "UpstreamTimeoutError"]
