"""Python client for GraFT server (standard library only).

    from graft_client import GraftClient, GraftError
    graft = GraftClient("http://127.0.0.1:8080")
    graft.count("apartment", "chair")["result"]
"""

from .client import BevView, FrameImage, GraftClient, GraftError

__all__ = ["BevView", "FrameImage", "GraftClient", "GraftError"]
