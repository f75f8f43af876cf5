"""One method per GraFT server route, over one kept-alive http.client connection."""

from __future__ import annotations

import base64
import http.client
import json
import os
import threading
import time
import urllib.parse
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

from .errors import TransportError, error_from
from .types import (AnswerResult, Health, Ready, ReloadReport, SceneDeleted, SceneList, SceneWritten,
                    ToolReply)

Json = Dict[str, Any]
# The statuses a request is retried on: the model gate is full (429) or the scenes are still
# loading (503). Either way the server did no work, so a POST is as safe to repeat as a GET.
RETRIED_STATUSES = (429, 503)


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


class GraftClient:
    """A GraFT server at `base_url` (default: $GRAFT_URL, else http://127.0.0.1:8080).

    `api_key` (default: $GRAFT_API_KEY) is sent as `Authorization: Bearer <key>`; `admin_key`
    on the scene writes instead. One HTTP connection is kept and reused for every call (calls
    from several threads take turns on it); `close()` or a `with` block ends it.

    A 429 (the model is busy) or 503 (scenes loading) is retried after the server's
    Retry-After (else `retry_wait_s`, doubling), up to `max_retries` times, unless the wait
    asked for is longer than `max_retry_wait_s`; then the RateLimitError or UnavailableError
    is raised with its `retry_after`.
    """

    def __init__(self, base_url: Optional[str] = None, api_key: Optional[str] = None,
                 timeout_s: float = 60.0, max_retries: int = 5, retry_wait_s: float = 0.5,
                 max_retry_wait_s: float = 30.0, admin_key: Optional[str] = None) -> None:
        self.base_url = (base_url or os.environ.get("GRAFT_URL") or "http://127.0.0.1:8080").rstrip("/")
        self.api_key = api_key if api_key is not None else os.environ.get("GRAFT_API_KEY") or None
        self.admin_key = admin_key
        self.timeout_s = timeout_s
        self.max_retries = max_retries
        self.retry_wait_s = retry_wait_s
        self.max_retry_wait_s = max_retry_wait_s
        url = urllib.parse.urlsplit(self.base_url)
        if url.scheme not in ("http", "https") or not url.hostname:
            raise ValueError(f"base_url must be an http:// or https:// URL, got {self.base_url!r}")
        self._https = url.scheme == "https"
        self._host, self._port, self._prefix = url.hostname, url.port, url.path.rstrip("/")
        self._connection: Optional[http.client.HTTPConnection] = None
        self._lock = threading.Lock()

    def __enter__(self) -> "GraftClient":
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self.close()

    def close(self) -> None:
        """Closes the kept connection; a later call opens a new one."""
        with self._lock:
            if self._connection is not None:
                self._connection.close()
                self._connection = None

    # ------------------------------------------------------------ service --
    def health(self) -> Health:
        return self._json("GET", "/health")

    def ready(self) -> Ready:
        return self._json("GET", "/ready")

    def tools(self) -> List[Json]:
        """The tool definitions in OpenAI function-calling form (GET /v1/tools)."""
        return self._json("GET", "/v1/tools")["tools"]

    # ------------------------------------------------------------- scenes --
    def scenes(self) -> SceneList:
        return self._json("GET", "/v1/scenes")

    def scene(self, scene_id: str) -> Json:
        return self._json("GET", f"/v1/scenes/{_segment(scene_id)}")

    def scene_graph(self, scene_id: str) -> Json:
        return self._json("GET", f"/v1/scenes/{_segment(scene_id)}/graph")

    # --------------------------------------------- live scenes (admin key) --
    def put_scene(self, scene_id: str, document: Any, take_over: bool = False,
                  if_match: Optional[str] = None) -> SceneWritten:
        """Creates or replaces a scene: `document` is a scene as a dict (any JSON format the
        server reads) or the bytes of a tar archive (formats made of folders). Returns the new
        version's summary; `scene_version` is what later replies on it carry."""
        if isinstance(document, (bytes, bytearray)):
            raw, content_type = bytes(document), "application/x-tar"
        else:
            raw, content_type = json.dumps(document).encode("utf-8"), "application/json"
        return self._write("PUT", self._scene_path(scene_id, take_over), raw, content_type, if_match)

    def delete_scene(self, scene_id: str, take_over: bool = False, if_match: Optional[str] = None) -> SceneDeleted:
        return self._write("DELETE", self._scene_path(scene_id, take_over), None, None, if_match)

    def reload(self) -> ReloadReport:
        """Re-reads the server's configured scene paths (what SIGHUP does); what changed."""
        return self._write("POST", "/v1/admin/reload", None, None, None)

    # -------------------------------------------------------------- tools --
    def tool(self, scene_id: str, name: str, arguments: Optional[Json] = None) -> ToolReply:
        """Any symbolic tool by name, with the arguments its definition in tools() names."""
        return self._json("POST", f"/v1/scenes/{_segment(scene_id)}/tools/{_segment(name)}", arguments or {})

    def count(self, scene_id: str, class_name: str) -> ToolReply:
        return self.tool(scene_id, "count", {"class": class_name})

    def size(self, scene_id: str, class_name: Optional[str] = None, object_id: Optional[str] = None) -> ToolReply:
        return self.tool(scene_id, "size", _present({"class": class_name, "object_id": object_id}))

    def distance(self, scene_id: str, class_a: str, class_b: str) -> ToolReply:
        return self.tool(scene_id, "distance", {"class_a": class_a, "class_b": class_b})

    def proximity(self, scene_id: str, anchor: str, candidates: Sequence[str]) -> ToolReply:
        return self.tool(scene_id, "proximity", {"anchor": anchor, "candidates": list(candidates)})

    def room(self, scene_id: str, room_id: Optional[str] = None) -> ToolReply:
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
               k: Optional[int] = None, include_evidence: Optional[bool] = None) -> AnswerResult:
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

    def _json(self, method: str, path: str, body: Optional[Json] = None) -> Any:
        _, _, data = self._request(method, path, body)
        return json.loads(data.decode("utf-8"))

    @staticmethod
    def _scene_path(scene_id: str, take_over: bool) -> str:
        return f"/v1/scenes/{_segment(scene_id)}" + ("?take_over=true" if take_over else "")

    def _write(self, method: str, path: str, raw: Optional[bytes], content_type: Optional[str],
               if_match: Optional[str]) -> Any:
        headers = {"Authorization": f"Bearer {self.admin_key}"} if self.admin_key else {}
        if content_type:
            headers["Content-Type"] = content_type
        if if_match:
            headers["If-Match"] = if_match
        _, _, data = self._request(method, path, raw=raw, headers=headers)
        return json.loads(data.decode("utf-8"))

    def _request(self, method: str, path: str, body: Optional[Json] = None, raw: Optional[bytes] = None,
                 headers: Optional[Dict[str, str]] = None) -> Tuple[int, http.client.HTTPMessage, bytes]:
        """`body` goes as JSON; `raw` as it is, with the Content-Type in `headers`, whose
        Authorization (the admin key) replaces the API key. Returns a 2xx reply; raises the
        GraftError of any other, after the retries of 429 and 503."""
        sent = {"Accept": "application/json"}
        data = raw
        if body is not None:
            data = json.dumps(body).encode("utf-8")
            sent["Content-Type"] = "application/json"
        if self.api_key:
            sent["Authorization"] = f"Bearer {self.api_key}"
        sent.update(headers or {})
        wait = self.retry_wait_s
        for attempt in range(self.max_retries + 1):
            status, reply_headers, payload = self._exchange(method, self._prefix + path, data, sent)
            if 200 <= status < 300:
                return status, reply_headers, payload
            error = error_from(status, payload, reply_headers)
            delay = error.retry_after if error.retry_after is not None else wait
            if status not in RETRIED_STATUSES or attempt == self.max_retries or delay > self.max_retry_wait_s:
                raise error
            time.sleep(delay)
            wait *= 2
        raise AssertionError("unreachable")

    def _exchange(self, method: str, target: str, data: Optional[bytes],
                  headers: Dict[str, str]) -> Tuple[int, http.client.HTTPMessage, bytes]:
        """One request on the kept connection. A kept connection the server closed meanwhile
        (its keep-alive timeout) fails before any reply: the request then goes once more, on a
        new connection."""
        with self._lock:
            reused = self._connection is not None
            while True:
                if self._connection is None:
                    opener = http.client.HTTPSConnection if self._https else http.client.HTTPConnection
                    self._connection = opener(self._host, self._port, timeout=self.timeout_s)
                try:
                    self._connection.request(method, target, body=data, headers=headers)
                    response = self._connection.getresponse()
                    payload = response.read()
                except (OSError, http.client.HTTPException) as e:
                    self._connection.close()
                    self._connection = None
                    stale = isinstance(e, (http.client.RemoteDisconnected, ConnectionResetError, BrokenPipeError))
                    if reused and stale:
                        reused = False
                        continue
                    raise TransportError(0, "transport_error", f"{method} {target}: {e}") from None
                if response.will_close:
                    self._connection.close()
                    self._connection = None
                return response.status, response.headers, payload


def _segment(value: str) -> str:
    """A path segment with everything but unreserved characters escaped."""
    return urllib.parse.quote(str(value), safe="")


def _present(fields: Json) -> Json:
    """The fields that were given (None means absent)."""
    return {key: value for key, value in fields.items() if value is not None}
