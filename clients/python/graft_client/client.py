"""One method per GraFT server route, over urllib and json."""

from __future__ import annotations

import base64
import json
import time
import urllib.error
import urllib.parse
import urllib.request
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence

Json = Dict[str, Any]


class GraftError(Exception):
    """The server's one error shape, {"error": {code, type, message, details}}, as an exception.

    `status` is the HTTP status; `retry_after` the seconds a 429 or 503 asked to wait, if any.
    A reply that is not the error shape (a proxy's HTML page, a dropped connection) becomes a
    GraftError too, with type "transport_error" and the reason in `message`.
    """

    def __init__(self, status: int, code: str, type: str, message: str,
                 details: Optional[Json] = None, retry_after: Optional[float] = None) -> None:
        super().__init__(f"{status} {type}: {message}")
        self.status = status
        self.code = code
        self.type = type
        self.message = message
        self.details: Json = details or {}
        self.retry_after = retry_after


@dataclass
class BevView:
    """A bird's-eye view: the PNG bytes and the reply's key, reading and geometry."""

    png: bytes
    reply: Json


@dataclass
class FrameImage:
    data: bytes
    content_type: str
    scene_version: str = ""  # the X-Graft-Scene-Version of the reply


def _retry_after(headers: Mapping[str, str]) -> Optional[float]:
    value = headers.get("Retry-After")
    if value is None:
        return None
    try:
        return max(0.0, float(value))
    except ValueError:
        return None  # an HTTP date: callers fall back to their own wait


def _error_from(status: int, body: bytes, headers: Mapping[str, str]) -> GraftError:
    retry_after = _retry_after(headers)
    try:
        error = json.loads(body.decode("utf-8"))["error"]
        return GraftError(status, str(error.get("code", status)), str(error.get("type", "")),
                          str(error.get("message", "")), error.get("details") or {}, retry_after)
    except (ValueError, KeyError, TypeError, AttributeError, UnicodeDecodeError):
        text = body.decode("utf-8", "replace")[:200]
        return GraftError(status, str(status), "transport_error",
                          f"HTTP {status} without the error shape: {text!r}", {}, retry_after)


class GraftClient:
    """A GraFT server at `base_url`.

    `api_key` is sent as `Authorization: Bearer <key>` where the server requires keys.
    While the server is still loading its scenes it answers 503; each call then waits
    (the server's Retry-After, else `loading_wait_s`) and tries again, up to
    `loading_retries` times, before raising the 503 as a GraftError.
    """

    def __init__(self, base_url: str = "http://127.0.0.1:8080", api_key: Optional[str] = None,
                 timeout_s: float = 60.0, loading_retries: int = 20, loading_wait_s: float = 0.5,
                 admin_key: Optional[str] = None) -> None:
        self.base_url = base_url.rstrip("/")
        self.api_key = api_key
        self.admin_key = admin_key
        self.timeout_s = timeout_s
        self.loading_retries = loading_retries
        self.loading_wait_s = loading_wait_s

    # ------------------------------------------------------------ service --
    def health(self) -> Json:
        return self._json("GET", "/health")

    def ready(self) -> Json:
        return self._json("GET", "/ready")

    def tools(self) -> List[Json]:
        """The tool definitions in OpenAI function-calling form (GET /v1/tools)."""
        return self._json("GET", "/v1/tools")["tools"]

    # ------------------------------------------------------------- scenes --
    def scenes(self) -> Json:
        return self._json("GET", "/v1/scenes")

    def scene(self, scene_id: str) -> Json:
        return self._json("GET", f"/v1/scenes/{_segment(scene_id)}")

    def scene_graph(self, scene_id: str) -> Json:
        return self._json("GET", f"/v1/scenes/{_segment(scene_id)}/graph")

    # --------------------------------------------- live scenes (admin key) --
    def put_scene(self, scene_id: str, document: Any, take_over: bool = False,
                  if_match: Optional[str] = None) -> Json:
        """Creates or replaces a scene: `document` is a scene as a dict (any JSON format the
        server reads) or the bytes of a tar archive (formats made of folders). Returns the new
        version's summary; `scene_version` is what later replies on it carry."""
        if isinstance(document, (bytes, bytearray)):
            raw, content_type = bytes(document), "application/x-tar"
        else:
            raw, content_type = json.dumps(document).encode("utf-8"), "application/json"
        return self._write("PUT", self._scene_path(scene_id, take_over), raw, content_type, if_match)

    def delete_scene(self, scene_id: str, take_over: bool = False, if_match: Optional[str] = None) -> Json:
        return self._write("DELETE", self._scene_path(scene_id, take_over), None, None, if_match)

    def reload(self) -> Json:
        """Re-reads the server's configured scene paths (what SIGHUP does); what changed."""
        return self._write("POST", "/v1/admin/reload", None, None, None)

    # -------------------------------------------------------------- tools --
    def tool(self, scene_id: str, name: str, arguments: Optional[Json] = None) -> Json:
        """Any symbolic tool by name, with the arguments its definition in tools() names."""
        return self._json("POST", f"/v1/scenes/{_segment(scene_id)}/tools/{_segment(name)}", arguments or {})

    def count(self, scene_id: str, class_name: str) -> Json:
        return self.tool(scene_id, "count", {"class": class_name})

    def size(self, scene_id: str, class_name: Optional[str] = None, object_id: Optional[str] = None) -> Json:
        return self.tool(scene_id, "size", _present({"class": class_name, "object_id": object_id}))

    def distance(self, scene_id: str, class_a: str, class_b: str) -> Json:
        return self.tool(scene_id, "distance", {"class_a": class_a, "class_b": class_b})

    def proximity(self, scene_id: str, anchor: str, candidates: Sequence[str]) -> Json:
        return self.tool(scene_id, "proximity", {"anchor": anchor, "candidates": list(candidates)})

    def room(self, scene_id: str, room_id: Optional[str] = None) -> Json:
        return self.tool(scene_id, "room", _present({"room_id": room_id}))

    # ---------------------------------------------------------------- BEV --
    def bev_relative_direction(self, scene_id: str, standing: str, facing: str, target: str,
                               classes: Optional[Sequence[str]] = None, width: Optional[int] = None,
                               height: Optional[int] = None) -> BevView:
        body = _present({"standing": standing, "facing": facing, "target": target,
                         "classes": list(classes) if classes is not None else None,
                         "width": width, "height": height})
        return self._bev(f"/v1/scenes/{_segment(scene_id)}/bev/relative-direction", body)

    def bev_route(self, scene_id: str, start: str, facing: str, target: str,
                  waypoints: Optional[Sequence[str]] = None, facing_mode: Optional[str] = None,
                  width: Optional[int] = None, height: Optional[int] = None) -> BevView:
        body = _present({"start": start, "facing": facing, "target": target,
                         "waypoints": list(waypoints) if waypoints is not None else None,
                         "facing_mode": facing_mode, "width": width, "height": height})
        return self._bev(f"/v1/scenes/{_segment(scene_id)}/bev/route", body)

    # ------------------------------------------------------------- frames --
    def frames(self, scene_id: str, offset: int = 0, limit: int = 100) -> Json:
        query = urllib.parse.urlencode({"offset": offset, "limit": limit})
        return self._json("GET", f"/v1/scenes/{_segment(scene_id)}/frames?{query}")

    def frame_image(self, scene_id: str, index: int) -> FrameImage:
        status, headers, data = self._request("GET", f"/v1/scenes/{_segment(scene_id)}/frames/{int(index)}/image")
        return FrameImage(data, headers.get("Content-Type", "application/octet-stream"),
                          headers.get("X-Graft-Scene-Version", ""))

    def rank_frames(self, scene_id: str, classes: Optional[Sequence[str]] = None,
                    object_ids: Optional[Sequence[str]] = None, k: Optional[int] = None,
                    params: Optional[Json] = None) -> Json:
        body = _present({"classes": list(classes) if classes is not None else None,
                         "object_ids": list(object_ids) if object_ids is not None else None,
                         "k": k, "params": params})
        return self._json("POST", f"/v1/scenes/{_segment(scene_id)}/frames/rank", body)

    def appearance_order(self, scene_id: str, classes: Sequence[str], params: Optional[Json] = None) -> Json:
        body = _present({"classes": list(classes), "params": params})
        return self._json("POST", f"/v1/scenes/{_segment(scene_id)}/appearance-order", body)

    # ------------------------------------------------------------- answer --
    def answer(self, scene_id: str, question: str, options: Optional[Sequence[str]] = None,
               backbone: Optional[str] = None, routing: Optional[str] = None, method: Optional[str] = None,
               k: Optional[int] = None, include_evidence: Optional[bool] = None) -> Json:
        """POST /v1/answer: the question routed to one module, answered by the rules or a model."""
        body = _present({"scene_id": scene_id, "question": question,
                         "options": list(options) if options is not None else None,
                         "backbone": backbone, "routing": routing, "method": method, "k": k,
                         "include_evidence": include_evidence})
        return self._json("POST", "/v1/answer", body)

    # ----------------------------------------------------------- plumbing --
    def _bev(self, path: str, body: Json) -> BevView:
        reply = self._json("POST", path, body)
        return BevView(base64.b64decode(reply["image"]["base64"]), reply)

    def _json(self, method: str, path: str, body: Optional[Json] = None) -> Json:
        _, _, data = self._request(method, path, body)
        return json.loads(data.decode("utf-8"))

    @staticmethod
    def _scene_path(scene_id: str, take_over: bool) -> str:
        return f"/v1/scenes/{_segment(scene_id)}" + ("?take_over=true" if take_over else "")

    def _write(self, method: str, path: str, raw: Optional[bytes], content_type: Optional[str],
               if_match: Optional[str]) -> Json:
        headers = {"Authorization": f"Bearer {self.admin_key}"} if self.admin_key else {}
        if content_type:
            headers["Content-Type"] = content_type
        if if_match:
            headers["If-Match"] = if_match
        _, _, data = self._request(method, path, raw=raw, headers=headers)
        return json.loads(data.decode("utf-8"))

    def _request(self, method: str, path: str, body: Optional[Json] = None, raw: Optional[bytes] = None,
                 headers: Optional[Dict[str, str]] = None):
        """`body` goes as JSON; `raw` as it is, with the Content-Type in `headers`, whose
        Authorization (the admin key) replaces the API key."""
        extra = headers or {}
        headers = {"Accept": "application/json"}
        data = raw
        if body is not None:
            data = json.dumps(body).encode("utf-8")
            headers["Content-Type"] = "application/json"
        if self.api_key:
            headers["Authorization"] = f"Bearer {self.api_key}"
        headers.update(extra)
        for attempt in range(self.loading_retries + 1):
            request = urllib.request.Request(self.base_url + path, data=data, headers=headers, method=method)
            try:
                with urllib.request.urlopen(request, timeout=self.timeout_s) as response:
                    return response.status, response.headers, response.read()
            except urllib.error.HTTPError as e:
                error = _error_from(e.code, e.read(), e.headers)
                if e.code != 503 or attempt == self.loading_retries:
                    raise error from None
                time.sleep(error.retry_after if error.retry_after is not None else self.loading_wait_s)
            except (urllib.error.URLError, OSError) as e:
                reason = getattr(e, "reason", e)
                raise GraftError(0, "0", "transport_error", f"{method} {path}: {reason}") from None
        raise AssertionError("unreachable")


def _segment(value: str) -> str:
    """A path segment with everything but unreserved characters escaped."""
    return urllib.parse.quote(str(value), safe="")


def _present(fields: Json) -> Json:
    """The fields that were given (None means absent)."""
    return {key: value for key, value in fields.items() if value is not None}
