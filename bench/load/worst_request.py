#!/usr/bin/env python3
"""CPU cost of the most expensive small requests: starts graft-server on the sample apartment and
sends, one at a time, requests of at most 10 KB that ask for the most work the API allows (a
JSON-RPC batch of bev_route calls on /mcp, a BEV at 4096 and at the 2048 cap, a frame ranking and
an appearance order over every class), printing each one's status, reply size and the server's
CPU time for it (utime + stime from /proc, so other processes on the machine do not count).

    python3 bench/load/worst_request.py BUILD_DIR [graft-server args...]
"""
import json
import os
import subprocess
import sys
import urllib.error
import urllib.request

from readiness import wait_until_ready

build = sys.argv[1]
binary = os.path.join(build, "server", "graft-server")
repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sample = os.path.join(repo, "data", "sample", "apartment", "scene.json")
server = subprocess.Popen([binary, "--config", os.path.join(repo, "config", "graft.json"), "--scenes", sample,
                           "--port", "0", "--set", "server.access_log=false", *sys.argv[2:]],
                          stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
port = int(server.stdout.readline().decode().rsplit(":", 1)[1])
base = f"http://127.0.0.1:{port}"
ticks = os.sysconf("SC_CLK_TCK")


def cpu_seconds():
    with open(f"/proc/{server.pid}/stat") as stat:
        fields = stat.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / ticks


def post(path, body):
    request = urllib.request.Request(base + path, data=body, method="POST",
                                     headers={"Content-Type": "application/json", "Accept": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=600) as reply:
            return reply.status, reply.read()
    except urllib.error.HTTPError as error:
        return error.code, error.read()


scene = json.load(open(sample))
classes = sorted({o["class"] for o in scene["objects"]})
route = {"start": "sofa", "facing": "tv", "target": "bed"}
bev_call = lambda i: {"jsonrpc": "2.0", "id": i, "method": "tools/call",
                      "params": {"name": "bev_route",
                                 "arguments": {"scene_id": "apartment", **route, "width": 4096, "height": 4096}}}
cases = [
    ("/mcp batch of 48 bev_route at 4096x4096", "/mcp", [bev_call(i) for i in range(48)]),
    ("REST bev/route at 4096x4096", "/v1/scenes/apartment/bev/route", {**route, "width": 4096, "height": 4096}),
    ("REST bev/route at 2048x2048 (the cap)", "/v1/scenes/apartment/bev/route", {**route, "width": 2048, "height": 2048}),
    ("REST frames/rank over every class", "/v1/scenes/apartment/frames/rank", {"classes": classes, "k": 8}),
    ("REST appearance-order of every class", "/v1/scenes/apartment/appearance-order", {"classes": classes}),
]
try:
    wait_until_ready(base)
    for name, path, document in cases:
        body = json.dumps(document).encode()
        assert len(body) <= 10240, (name, len(body))
        before = cpu_seconds()
        status, reply = post(path, body)
        print(f"{name}: {len(body)} B body -> {status}, {len(reply)} B reply, {cpu_seconds() - before:.2f} s CPU")
finally:
    server.terminate()
    server.wait(timeout=10)
