#!/usr/bin/env python3
"""Memory given back after large DELETEs: starts graft-server with an admin key, then six times
PUTs a generated scene of OBJECTS objects (default 100,000; one JSON document of about 20 MB)
and DELETEs it, printing the server's resident memory (VmRSS) and graft_scene_versions_live
after each DELETE. Extra arguments go to graft-server, e.g. `--set live.malloc_arena_max=0`
for glibc's default arenas.

    python3 bench/load/delete_memory.py BUILD_DIR [OBJECTS] [graft-server args...]
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

from readiness import wait_until_ready

build = sys.argv[1]
objects = int(sys.argv[2]) if len(sys.argv) > 2 else 100000
extra = sys.argv[3:]
binary = os.path.join(build, "server", "graft-server")
repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sample = os.path.join(repo, "data", "sample", "apartment", "scene.json")
data_dir = tempfile.mkdtemp(prefix="graft-delete-memory-")
server = subprocess.Popen([binary, "--config", os.path.join(repo, "config", "graft.json"), "--scenes", sample,
                           "--port", "0", "--set", f"live.data_dir={data_dir}", "--set", "server.access_log=false",
                           *extra],
                          stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                          env={**os.environ, "GRAFT_ADMIN_KEYS": "bench-admin"})
port = int(server.stdout.readline().decode().rsplit(":", 1)[1])
base = f"http://127.0.0.1:{port}"


def call(method, path, body=None):
    request = urllib.request.Request(base + path, data=body, method=method,
                                     headers={"Authorization": "Bearer bench-admin", "Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=600) as reply:
            return reply.read()
    except urllib.error.HTTPError as error:
        sys.exit(f"{method} {path}: {error.code} {error.read()[:300]!r}")


def rss_mb():
    with open(f"/proc/{server.pid}/status") as status:
        return int(re.search(r"VmRSS:\s+(\d+)", status.read()).group(1)) / 1024


def live_versions():
    return int(re.search(rb"graft_scene_versions_live (\d+)", call("GET", "/metrics")).group(1))


def grid_scene(count):
    return {"format": "graft.scene/1", "scene_id": "big",
            "objects": [{"id": f"o{i}", "class": f"box{i % 50}",
                         "box": {"center": [2.0 * (i % 300), 2.0 * (i // 300), 0.5], "extents": [1, 1, 1],
                                 "rotation": [1, 0, 0, 0]}, "normal": [0, 0, 1]}
                        for i in range(count)]}


try:
    wait_until_ready(base)
    body = json.dumps(grid_scene(objects)).encode()
    curve = [rss_mb()]
    print(f"ready: RSS {curve[0]:.0f} MB, live versions {live_versions()}; "
          f"scene of {objects} objects, {len(body) / 1e6:.1f} MB; server args {' '.join(extra) or '(none)'}")
    for cycle in range(1, 7):
        started = time.monotonic()
        call("PUT", "/v1/scenes/big", body)
        after_put = rss_mb()
        call("DELETE", "/v1/scenes/big")
        time.sleep(0.2)  # the last holder frees the version as its request ends
        curve.append(rss_mb())
        print(f"cycle {cycle}: RSS {after_put:.0f} MB with it, {curve[-1]:.0f} MB after DELETE, "
              f"live versions {live_versions()} ({time.monotonic() - started:.1f} s)")
    print("curve (MB, after each DELETE): " + " -> ".join(f"{value:.0f}" for value in curve))
finally:
    server.terminate()
    server.wait(timeout=10)
