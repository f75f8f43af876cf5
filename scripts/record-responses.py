#!/usr/bin/env python3
"""Records what a graft-server binary answers to a fixed set of requests, so
two builds can be proved to answer byte for byte alike.

  record-responses.py SERVER_BINARY OUTPUT.json [--mock-model BINARY]
  record-responses.py --compare A.json B.json

The server runs on a free loopback port with the repo's config/graft.json, the
bundled sample scene (data/sample/apartment) and, when GRAFT_SHARED_DIR is set,
the shared VSI-Bench scenes (GRAFT_SHARED_DIR/data/vsibench/meta) and scene
graphs (GRAFT_SHARED_DIR/data/scenegraphs: Spark-DSG, Matterport3D). The mock
model (default: the one built beside the server) answers the model-backed
requests. Replayed, in order:
  * every loaded scene's summary and graph (what each importer built);
  * every shared question through POST /v1/answer (rules backbone, evidence);
  * the exchanges of the OpenAPI response check: every operation's success
    forms and refusals, the admin writes, and the 401/403 replies with
    inbound keys.
Each exchange keeps the request and the reply's status, the headers that
matter and the body (text as is, anything else as its sha256), with the
volatile parts normalised: request ids, *_ms and *seconds timings, ports, "created" times and
the timing series of /metrics. --compare exits 1 naming the first exchanges
that differ, 0 when the recordings are identical.
"""
import argparse
import hashlib
import http.client
import json
import os
import re
import select
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
FORMAT = "graft.recording/1"
KEPT_HEADERS = ("content-type", "x-graft-scene-version", "www-authenticate", "allow", "retry-after", "etag",
                "location", "access-control-allow-origin", "access-control-allow-methods",
                "access-control-allow-headers", "mcp-protocol-version")
TEXT_TYPES = ("application/json", "application/yaml", "text/", "application/javascript", "application/x-ndjson")
ADMIN_KEY = "recorder-admin-key"
API_KEY = "recorder-api-key"
SCENE = "/v1/scenes/apartment"
DIRECTION_QUESTION = ("If I am standing by the sofa and facing the tv, is the stove to my front-left, front-right, "
                      "back-left, or back-right?")
OPTIONS = ["A. back-right", "B. front-right", "C. front-left", "D. back-left"]


def merge_patch(target, patch):
    """RFC 7386, as the tests' write_config merges a patch into the config."""
    if not isinstance(patch, dict):
        return patch
    result = dict(target) if isinstance(target, dict) else {}
    for key, value in patch.items():
        if value is None:
            result.pop(key, None)
        else:
            result[key] = merge_patch(result.get(key), value)
    return result


def read_listening_port(process, what, pattern):
    """The port in the first line the process prints (within 30 s)."""
    ready, _, _ = select.select([process.stdout], [], [], 30)
    line = process.stdout.readline().decode("utf-8", "replace") if ready else ""
    match = re.search(pattern, line)
    if not match:
        raise RuntimeError(f"{what} did not start (said {line!r})")
    return int(match.group(1))


class Process:
    def __init__(self, args, log_path, what, pattern):
        self.log_path = log_path
        with open(log_path, "wb") as log:
            self.process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=log, stdin=subprocess.DEVNULL)
        try:
            self.port = read_listening_port(self.process, what, pattern)
        except Exception:
            self.stop()
            raise RuntimeError(f"{what} did not start; log:\n{Path(log_path).read_text(errors='replace')}")

    def stop(self):
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


def raw_exchange(port, method, path, body=b"", headers=None):
    """One request on its own connection (Connection: close); a server that
    answers before it has read the body (413) still gets its reply read."""
    headers = dict(headers or {})
    lines = [f"{method} {path} HTTP/1.1"]
    if "Host" not in headers:
        lines.append(f"Host: 127.0.0.1:{port}")
    for name, value in headers.items():
        lines.append(f"{name}: {value}")
    if body or method in ("POST", "PUT"):
        lines.append(f"Content-Length: {len(body)}")
    lines.append("Connection: close")
    head = ("\r\n".join(lines) + "\r\n\r\n").encode("latin-1")
    sock = socket.create_connection(("127.0.0.1", port), timeout=60)
    try:
        try:
            sock.sendall(head + body)
        except (BrokenPipeError, ConnectionResetError):
            pass
        response = http.client.HTTPResponse(sock, method=method)
        response.begin()
        data = response.read()
        return response.status, {k.lower(): v for k, v in response.getheaders()}, data
    finally:
        sock.close()


TIMING = re.compile(r'("(?:[A-Za-z0-9_]*_ms|[A-Za-z0-9_]*_seconds|seconds)"\s*:\s*)(\[[^\[\]]*\]|\{[^{}]*\}|-?[0-9][0-9.eE+-]*)')
NUMBER = re.compile(r'-?[0-9][0-9.eE+-]*')


def normalised(text, request_id, path, ports):
    """The reply with what differs from run to run replaced by a placeholder."""
    if request_id:
        text = text.replace(request_id, "<request-id>")
    for name, port in ports.items():
        text = text.replace(f"127.0.0.1:{port}", f"127.0.0.1:<{name}-port>")
    text = TIMING.sub(lambda m: m.group(1) + NUMBER.sub('"<ms>"', m.group(2)), text)
    text = re.sub(r'("created"\s*:\s*)[0-9]+', r'\1"<time>"', text)
    text = re.sub(r"after [0-9]+ milliseconds", "after <n> milliseconds", text)  # libcurl's timeout message
    if path.split("?")[0] == "/metrics":
        # Durations, readiness polls while loading and connections still
        # closing depend on the clock.
        text = re.sub(r'^((?:graft_\w*seconds\w*|graft_http_connections_open|\w+\{route="/ready".*\})'
                      r'(?:\{.*\})?) \S+$', r"\1 <value>", text, flags=re.M)
    return text


class Recorder:
    def __init__(self, run):
        self.run = run
        self.exchanges = []
        self.port = None
        self.ports = {}  # name -> port, normalised where a reply names them

    def send(self, method, path, body="", headers=None, content_type="application/json"):
        body_bytes = body.encode() if isinstance(body, str) else body
        headers = dict(headers or {})
        if body_bytes or method in ("POST", "PUT"):
            headers.setdefault("Content-Type", content_type)
        status, reply_headers, data = raw_exchange(self.port, method, path, body_bytes, headers)
        request = {"method": method, "path": path, "headers": headers}
        if len(body_bytes) > 4096:
            request["body_sha256"] = hashlib.sha256(body_bytes).hexdigest()
        else:
            request["body"] = body_bytes.decode("utf-8", "replace")
        kept = {name: reply_headers[name] for name in KEPT_HEADERS if name in reply_headers}
        reply = {"status": status, "headers": kept}
        content_type_reply = reply_headers.get("content-type", "")
        if content_type_reply.startswith(TEXT_TYPES) or (not data):
            reply["body"] = normalised(data.decode("utf-8", "replace"), reply_headers.get("x-request-id"), path,
                                       self.ports)
        else:
            reply["body_sha256"] = hashlib.sha256(data).hexdigest()
            reply["body_bytes"] = len(data)
        self.exchanges.append({"run": self.run, "n": len(self.exchanges), "request": request, "response": reply})
        return status, data

    def post(self, path, body, headers=None):
        return self.send("POST", path, json.dumps(body), headers)


class Mock:
    def __init__(self, binary, log_path):
        self.process = Process([str(binary), "--port", "0"], log_path, "mock-model-server", r"listening on (\d+)")
        self.port = self.process.port

    def script(self, items):
        status, _, data = raw_exchange(self.port, "POST", "/_mock/script", json.dumps(items).encode(),
                                       {"Content-Type": "application/json"})
        if status != 200:
            raise RuntimeError(f"mock script refused: {data!r}")


def start_server(binary, config_patch, scenes, work, name):
    config = merge_patch(json.loads((REPO / "config" / "graft.json").read_text()), config_patch)
    config_path = work / f"{name}.json"
    config_path.write_text(json.dumps(config, indent=1))
    args = [str(binary), "--config", str(config_path), "--port", "0", "--scenes", *map(str, scenes)]
    server = Process(args, work / f"{name}.log", "graft-server", r"listening on http://[^:]+:(\d+)")
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        try:
            if raw_exchange(server.port, "GET", "/ready")[0] == 200:
                return server
        except OSError:
            pass
        time.sleep(0.1)
    server.stop()
    raise RuntimeError(f"graft-server never became ready; log:\n{(work / f'{name}.log').read_text(errors='replace')}")


def shared_data():
    """The shared scene paths and VSI-Bench questions (none without GRAFT_SHARED_DIR)."""
    shared = os.environ.get("GRAFT_SHARED_DIR", "")
    data = Path(shared) / "data" if shared else None
    if not data or not (data / "vsibench" / "questions").is_dir():
        return [], []
    questions = []
    for file in sorted((data / "vsibench" / "questions").glob("*.json")):
        questions.extend(json.loads(file.read_text())["questions"])
    graphs = sorted(p for p in (data / "scenegraphs").glob("*") if p.suffix in (".json", ".house"))
    return [data / "vsibench" / "meta", *graphs], questions


def describe_every_scene(r):
    status, listing = r.send("GET", "/v1/scenes")
    if status != 200:
        raise RuntimeError(f"GET /v1/scenes answered {status}")
    for scene in json.loads(listing)["scenes"]:
        r.send("GET", f"/v1/scenes/{scene['id']}")
        r.send("GET", f"/v1/scenes/{scene['id']}/graph")


def ask_shared_questions(r, questions):
    for q in questions:
        body = {"scene_id": q["scene_name"], "question": q["question"], "backbone": "rules", "include_evidence": True}
        if "options" in q:
            body["options"] = q["options"]
        r.post("/v1/answer", body)


def small_scene():
    def box(x, y, z, w, d, h):
        return {"center": [x, y, z], "extents": [w, d, h], "rotation": [1, 0, 0, 0]}
    return {"format": "graft.scene/1", "scene_id": "recorder_studio",
            "rooms": [{"id": "studio", "box": box(2.5, 2, 1.3, 5, 4, 2.6)}],
            "objects": [{"id": "bed_1", "class": "bed", "room": "studio", "box": box(2.5, 2, 0.3, 1.6, 2.0, 0.6),
                         "normal": [0, -1, 0]},
                        {"id": "ns_1", "class": "night stand", "room": "studio", "box": box(1.3, 2.8, 0.3, 0.4, 0.4, 0.6),
                         "normal": [0, -1, 0]}]}


def tricky_frames_scene():
    """A scene whose frame images are a missing file and a path out of its folder."""
    scene = dict(small_scene(), scene_id="tricky")
    frame = {"timestamp": 0.0,
             "world_from_cam": {"rotation": [[1, 0, 0], [0, 0, 1], [0, -1, 0]], "translation": [0, -2, 1.2]},
             "intrinsics": {"fx": 300, "fy": 300, "cx": 160, "cy": 120, "width": 320, "height": 240}}
    scene["frames"] = [dict(frame, index=0, image="frames/missing.png"),
                       dict(frame, index=1, timestamp=1.0, image="../secret.png")]
    return scene


def exercise_every_operation(r, mock):
    """The open server's exchanges of openapi_responses_test.cpp."""
    s = SCENE
    for method, path, body in [("GET", "/health", ""), ("HEAD", "/health", ""), ("POST", "/health", "{}"),
                               ("GET", "/ready", ""), ("DELETE", "/ready", ""), ("GET", "/v1/scenes", ""),
                               ("PUT", "/v1/scenes", "{}"), ("GET", s, ""), ("GET", "/v1/scenes/nope", ""),
                               ("POST", s, "{}"), ("GET", s + "/graph", ""), ("GET", "/v1/scenes/nope/graph", ""),
                               ("DELETE", s + "/graph", ""), ("GET", "/v1/tools", ""), ("POST", "/v1/tools", "{}")]:
        r.send(method, path, body)
    r.send("POST", s + "/tools/count")
    for path, body in [("/tools/count", {"class": "chair"}), ("/tools/count", {"class": "unicorn"}),
                       ("/tools/count", {"class": 3}), ("/tools/size", {"class": "sofa"}),
                       ("/tools/size", {"class": "chair"}), ("/tools/size", {}),
                       ("/tools/distance", {"class_a": "sofa", "class_b": "tv"}), ("/tools/distance", {"class_a": "sofa"}),
                       ("/tools/proximity", {"anchor": "sofa", "candidates": ["tv", "stove", "bed"]}),
                       ("/tools/proximity", {"anchor": "sofa", "candidates": []}), ("/tools/room", {}),
                       ("/tools/room", {"room_id": "living_room"}), ("/tools/room", {"room_id": "attic"}),
                       ("/tools/room", {"room_id": "attic", "extra": 1})]:
        r.post(s + path, body)
    r.send("POST", s + "/tools/count", '{"class": ')

    direction = {"standing": "sofa", "facing": "tv", "target": "stove"}
    route = {"start": "bed", "facing": "wardrobe", "waypoints": ["desk"], "target": "sofa"}
    png = {"Accept": "image/png"}
    r.post(s + "/bev/relative-direction", direction)
    r.post(s + "/bev/relative-direction", direction, png)
    r.post(s + "/bev/relative-direction", {"standing": "sofa", "facing": "sofa", "target": "tv"})
    r.post(s + "/bev/relative-direction", {"standing": "sofa", "facing": "tv", "target": "unicorn"})
    r.post(s + "/bev/relative-direction", dict(direction, width=64))
    r.post(s + "/bev/route", route)
    r.post(s + "/bev/route", route, png)
    r.post(s + "/bev/route", {"start": "bed", "facing": "wardrobe"})
    r.post(s + "/bev/route", {"start": "bed", "facing": "bed", "facing_mode": "back_to", "target": "attic door"})

    for path in ["/frames", "/frames?offset=2&limit=3", "/frames?offset=-1", "/frames?limit=many",
                 "/frames/0/image", "/frames/99999/image", "/frames/first/image"]:
        r.send("GET", s + path)
    r.send("GET", "/v1/scenes/nope/frames")
    r.send("GET", "/v1/scenes/tricky/frames/0/image")
    r.send("GET", "/v1/scenes/tricky/frames/1/image")
    r.send("POST", s + "/frames", "{}")
    r.send("POST", s + "/frames/0/image", "{}")
    r.post(s + "/frames/rank", {"classes": ["sofa"], "k": 2})
    r.post(s + "/frames/rank", {"classes": ["unicorn"]})
    r.post(s + "/frames/rank", {})
    r.post(s + "/frames/rank", {"classes": ["sofa"], "params": {"d_max": "far"}})
    r.post(s + "/appearance-order", {"classes": ["bed", "toilet", "sofa"]})
    r.post(s + "/appearance-order", {"classes": []})
    r.post(s + "/appearance-order", {"classes": ["sofa", "couch"]})

    def ask(body):
        r.post("/v1/answer", dict({"scene_id": "apartment"}, **body))
    ask({"question": "How many chair(s) are in this room?"})
    ask({"question": DIRECTION_QUESTION, "options": OPTIONS, "include_evidence": False})
    ask({"question": "What color is the sofa?"})
    mock.script([{"text": "Looking at the arrow: (C) front-left."}])
    ask({"question": DIRECTION_QUESTION, "options": OPTIONS, "backbone": "mllm"})
    mock.script([{"tool_call": {"name": "distance", "arguments": {"class_a": "sofa", "class_b": "tv"}}},
                 {"text": "The distance is 4.2 m."}])
    ask({"question": "Measuring from the closest point of each object, what is the distance between the sofa "
                     "and the tv (in meters)?", "backbone": "mllm", "routing": "model"})
    mock.script([{"text": "The sofa is grey."}])
    ask({"question": "What color is the sofa?", "backbone": "mllm", "method": "video", "k": 2})
    ask({"question": "How many chair(s) are in this room?", "backbone": "oracle"})
    ask({"question": "How many chair(s) are in this room?", "k": 0})
    ask({"question": "Sing me a song about the weather."})
    ask({"scene_id": "nope", "question": "How many chair(s) are in this room?"})
    mock.script([{"fault": "status", "status": 500}, {"fault": "status", "status": 500}])
    ask({"question": "What color is the sofa?", "backbone": "mllm"})
    mock.script([{"fault": "delay", "ms": 5000, "text": "late"}])
    ask({"question": "What color is the sofa?", "backbone": "mllm"})
    r.send("GET", "/v1/answer")

    r.send("GET", "/v1/models")
    r.send("GET", "/v1/models/graft/apartment")
    r.send("GET", "/v1/models/graft/nope")
    count_turn = [{"role": "user", "content": "How many chair(s) are in this room?"}]
    r.post("/v1/chat/completions", {"model": "graft/apartment", "messages": count_turn})
    r.post("/v1/chat/completions", {"model": "graft/apartment", "messages": count_turn, "stream": True,
                                    "stream_options": {"include_usage": True}})
    mock.script([{"text": "(C) front-left."}])
    r.post("/v1/chat/completions", {"model": "graft/apartment",
                                    "messages": [{"role": "user", "content": DIRECTION_QUESTION}],
                                    "graft": {"options": OPTIONS, "backbone": "mllm"}})
    r.post("/v1/chat/completions", {"model": "gpt-4o", "messages": count_turn})
    r.post("/v1/chat/completions", {"model": "graft/apartment"})
    r.post("/v1/chat/completions", {"model": "graft/apartment",
                                    "messages": [{"role": "user", "content": "Sing me a song."}]})
    r.send("GET", "/v1/chat/completions")
    r.send("POST", "/v1/models")

    call = {"jsonrpc": "2.0", "id": 1, "method": "tools/call",
            "params": {"name": "count", "arguments": {"scene_id": "apartment", "class": "chair"}}}
    r.post("/mcp", call)
    r.post("/mcp", [call, {"jsonrpc": "2.0", "id": "b", "method": "ping"}])
    r.post("/mcp", {"jsonrpc": "2.0", "method": "notifications/initialized"})
    r.send("POST", "/mcp", "{not json")
    r.post("/mcp", {"jsonrpc": "2.0", "id": 2, "method": "ping"}, {"MCP-Protocol-Version": "1999-01-01"})
    r.send("GET", "/mcp")

    for path in ["/", "/inspector/inspector.js", "/inspector/inspector.css", "/inspector/missing.js", "/openapi.yaml"]:
        r.send("GET", path)
    r.send("DELETE", "/openapi.yaml")
    for path in ["/", "/inspector/inspector.js", "/openapi.yaml", "/mcp"]:
        r.send("OPTIONS", path)

    oversized = '{"class": "' + "a" * (1100 * 1024) + '"}'
    for route_path in ["/tools/count", "/tools/size", "/tools/distance", "/tools/proximity", "/tools/room",
                       "/bev/relative-direction", "/bev/route", "/frames/rank", "/appearance-order"]:
        r.send("GET", s + route_path)
        r.post("/v1/scenes/nope" + route_path, {})
        r.send("POST", s + route_path, "class=chair", content_type="application/x-www-form-urlencoded")
        r.send("POST", s + route_path, oversized)
    r.send("POST", "/v1/answer", "question=hi", content_type="text/plain")
    r.send("POST", "/v1/answer", oversized)

    for path in ["/health", "/ready", "/metrics", "/v1/scenes", s, s + "/graph", "/v1/tools", s + "/tools/count",
                 s + "/tools/size", s + "/tools/distance", s + "/tools/proximity", s + "/tools/room",
                 s + "/bev/relative-direction", s + "/bev/route", s + "/frames", s + "/frames/0/image",
                 s + "/frames/rank", s + "/appearance-order", "/v1/answer", "/v1/models", "/v1/models/graft/apartment",
                 "/v1/chat/completions"]:
        r.send("OPTIONS", path)
    r.send("OPTIONS", "/v1/answer", "", {"Origin": "https://app.example", "Access-Control-Request-Method": "POST"})
    r.send("OPTIONS", "/v1/tools", "", {"Host": "rebound.example"})
    r.send("POST", "/metrics", "{}")
    r.send("GET", "/v1/scenes", "", {"Host": "rebound.example"})
    r.send("GET", "/v1/tools", "", {f"X-Filler-{i}": "1" for i in range(150)})


def exercise_scene_writes(r):
    admin = {"Authorization": "Bearer " + ADMIN_KEY}
    scene = json.dumps(small_scene())
    r.send("PUT", "/v1/scenes/kitchen", scene, admin)
    r.send("PUT", "/v1/scenes/kitchen", scene, admin)
    r.send("PUT", "/v1/scenes/kitchen", '{"format": "graft.scene/1"}', admin)
    r.send("PUT", "/v1/scenes/kitchen", scene, {"Authorization": "Bearer wrong"})
    r.send("PUT", "/v1/scenes/kitchen", scene, dict(admin, **{"If-Match": "1-0000000000000000"}))
    r.send("PUT", "/v1/scenes/kitchen", "a=1", admin, "text/plain")
    r.send("PUT", "/v1/scenes/apartment", scene, admin)
    r.send("POST", "/v1/admin/reload", "", admin)
    r.send("POST", "/v1/admin/reload", "")
    r.send("GET", "/v1/admin/reload", "", admin)
    r.send("OPTIONS", "/v1/admin/reload")
    frame = {"index": 9, "timestamp": 9.0,
             "world_from_cam": {"rotation": [[1, 0, 0], [0, 0, 1], [0, -1, 0]], "translation": [1, -1, 1.5]},
             "intrinsics": {"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480}}
    r.send("POST", "/v1/scenes/kitchen/frames", json.dumps({"frames": [frame]}), admin)
    r.send("POST", "/v1/scenes/kitchen/frames", json.dumps({"frames": [frame]}), admin)
    r.send("POST", "/v1/scenes/apartment/frames", json.dumps({"frames": [frame]}), admin)
    r.send("DELETE", "/v1/scenes/kitchen", "", admin)
    r.send("DELETE", "/v1/scenes/kitchen", "", admin)
    r.send("DELETE", "/v1/scenes/apartment", "", admin)
    r.send("GET", "/metrics")  # after everything, so its counters cover the whole run


def exercise_keyed(r):
    """The keyed server's exchanges: 401 without or with a wrong key, 403 for writes without admin keys."""
    s = SCENE
    r.send("GET", "/health")
    r.send("GET", "/ready")
    r.send("OPTIONS", "/v1/answer")
    for path in ["/metrics", "/v1/scenes", s, s + "/graph", "/v1/tools", s + "/frames", s + "/frames/0/image",
                 "/v1/models", "/v1/models/graft/apartment"]:
        r.send("GET", path)
        r.send("GET", path, "", {"Authorization": "Basic b3BlbmFwaTprZXk="})
    for path in [s + "/tools/count", s + "/tools/size", s + "/tools/distance", s + "/tools/proximity",
                 s + "/tools/room", s + "/bev/relative-direction", s + "/bev/route", s + "/frames/rank",
                 s + "/appearance-order", "/v1/answer", "/v1/chat/completions"]:
        r.post(path, {})
        r.post(path, {}, {"Authorization": "Bearer not-the-key"})
    key = {"Authorization": "Bearer " + API_KEY}
    r.send("GET", "/v1/scenes", "", key)
    r.send("PUT", s, "{}", key)
    r.send("POST", "/v1/admin/reload", "", key)
    r.send("GET", "/")
    r.send("GET", "/openapi.yaml")
    r.post("/mcp", {"jsonrpc": "2.0", "id": 1, "method": "ping"})
    r.post("/mcp", {"jsonrpc": "2.0", "id": 1, "method": "ping"}, key)


def record(server_binary, mock_binary, output):
    shared_scenes, questions = shared_data()
    scenes = [REPO / "data" / "sample" / "apartment" / "scene.json", *shared_scenes]
    exchanges = []
    with tempfile.TemporaryDirectory(prefix="graft-record-") as temp:
        work = Path(temp)
        (work / "admin.keys").write_text(ADMIN_KEY + "\n")
        (work / "api.keys").write_text(API_KEY + "\n")
        (work / "tricky").mkdir()
        (work / "tricky" / "scene.json").write_text(json.dumps(tricky_frames_scene()))
        scenes.append(work / "tricky" / "scene.json")
        mock = Mock(mock_binary, work / "mock.log")
        try:
            model = {"base_url": f"http://127.0.0.1:{mock.port}/v1", "model": "mock-vlm", "timeout_s": 1.5,
                     "attempt_timeout_s": 1.5, "retries": 1, "api_key_env": "GRAFT_RECORDER_UNSET_KEY"}
            server_patch = {"api_keys_env": "GRAFT_RECORDER_UNSET_KEYS", "admin_keys_env": "GRAFT_RECORDER_UNSET_KEYS"}
            runs = [("open", {"model": model, "live": {"data_dir": str(work / "live-open")},
                              "server": dict(server_patch, cors_allowed_origins=["https://app.example"],
                                             admin_keys_file=str(work / "admin.keys"))},
                     lambda r: (describe_every_scene(r), ask_shared_questions(r, questions),
                                exercise_every_operation(r, mock), exercise_scene_writes(r))),
                    ("keyed", {"model": model, "live": {"data_dir": str(work / "live-keyed")},
                               "server": dict(server_patch, api_keys_file=str(work / "api.keys"))},
                     exercise_keyed)]
            for name, patch, exercise in runs:
                server = start_server(server_binary, patch, scenes, work, name)
                try:
                    recorder = Recorder(name)
                    recorder.port = server.port
                    recorder.ports = {"mock": mock.port, "server": server.port}
                    exercise(recorder)
                    exchanges.extend(recorder.exchanges)
                finally:
                    server.stop()
        finally:
            mock.process.stop()
    document = {"format": FORMAT, "shared_questions": len(questions), "exchanges": exchanges}
    Path(output).write_text(json.dumps(document, indent=1, ensure_ascii=False) + "\n")
    print(f"recorded {len(exchanges)} exchanges ({len(questions)} shared questions) to {output}")


def describe(exchange):
    request = exchange["request"]
    return f'#{exchange["n"]} ({exchange["run"]}) {request["method"]} {request["path"]}'


def first_difference(a, b, prefix=""):
    """Where two JSON values first differ, as a path and both values (shortened)."""
    if isinstance(a, dict) and isinstance(b, dict):
        for key in list(a) + [k for k in b if k not in a]:
            if a.get(key, "<absent>") != b.get(key, "<absent>"):
                return first_difference(a.get(key, "<absent>"), b.get(key, "<absent>"), f"{prefix}.{key}")
    if isinstance(a, str) and isinstance(b, str):
        at = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        return f"{prefix} at character {at}: {a[max(0, at - 40):at + 60]!r} vs {b[max(0, at - 40):at + 60]!r}"
    return f"{prefix}: {json.dumps(a)[:200]} vs {json.dumps(b)[:200]}"


def compare(path_a, path_b, shown=10):
    a = json.loads(Path(path_a).read_text())
    b = json.loads(Path(path_b).read_text())
    differing = [(x, y) for x, y in zip(a["exchanges"], b["exchanges"]) if x != y]
    for x, y in differing[:shown]:
        print(f"differs: {describe(x)}\n  {first_difference(x, y)}")
    if len(differing) > shown:
        print(f"... and {len(differing) - shown} more differing exchanges")
    if len(a["exchanges"]) != len(b["exchanges"]):
        print(f"exchange counts differ: {len(a['exchanges'])} in {path_a}, {len(b['exchanges'])} in {path_b}")
    if a.get("shared_questions") != b.get("shared_questions"):
        print(f"shared question counts differ: {a.get('shared_questions')} vs {b.get('shared_questions')}")
    if differing or a.get("shared_questions") != b.get("shared_questions") or len(a["exchanges"]) != len(b["exchanges"]):
        return 1
    print(f"identical: {len(a['exchanges'])} exchanges")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--compare", nargs=2, metavar=("A", "B"), help="diff two recordings")
    parser.add_argument("server", nargs="?", help="the graft-server binary")
    parser.add_argument("output", nargs="?", help="where to write the recording")
    parser.add_argument("--mock-model", help="the mock-model-server binary (default: the one built beside the server)")
    args = parser.parse_args()
    if args.compare:
        return compare(*args.compare)
    if not args.server or not args.output:
        parser.error("give SERVER_BINARY and OUTPUT, or --compare A B")
    server = Path(args.server).resolve()
    mock = Path(args.mock_model) if args.mock_model else server.parent.parent / "tests" / "mock_model" / "mock-model-server"
    if not mock.is_file():
        parser.error(f"no mock model at {mock} (build mock-model-server, or pass --mock-model)")
    record(server, mock, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
