#!/usr/bin/env python3
"""Memory of live scene replacements: starts graft-server on the sample apartment with an admin
key, PUTs the sample scene (35 objects, 231 frames) under a new id N times, alternating two
contents, and prints the server's resident memory (VmRSS) and graft_scene_versions_live before,
during and after. Versions are freed when no request holds them, so the live count stays at the
served scenes; RSS shows what the allocator keeps. The same N PUTs to the bare cpp-httplib floor
(bench/load/floor_server.cpp, a constant reply) in the same run give the HTTP cost of the upload
alone, so the PUT time is also given as a ratio to it.

    python3 bench/load/live_memory.py BUILD_DIR [N]
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.request

from readiness import wait_until_ready

build = sys.argv[1]
binary = os.path.join(build, "server", "graft-server")
floor_binary = os.path.join(build, "bench", "load-floor-server")
count = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sample = os.path.join(repo, "data", "sample", "apartment", "scene.json")
data_dir = tempfile.mkdtemp(prefix="graft-live-memory-")
server = subprocess.Popen([binary, "--config", os.path.join(repo, "config", "graft.json"), "--scenes", sample,
                           "--port", "0", "--set", f"live.data_dir={data_dir}", "--set", "server.access_log=false"],
                          stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                          env={**os.environ, "GRAFT_ADMIN_KEYS": "bench-admin"})
port = int(server.stdout.readline().decode().rsplit(":", 1)[1])
base = f"http://127.0.0.1:{port}"


def call(method, path, body=None, at=None):
    request = urllib.request.Request((at or base) + path, data=body, method=method,
                                     headers={"Authorization": "Bearer bench-admin", "Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=60) as reply:
        return reply.read()


def rss_kb():
    with open(f"/proc/{server.pid}/status") as status:
        return int(re.search(r"VmRSS:\s+(\d+)", status.read()).group(1))


def live_versions():
    return int(re.search(rb"graft_scene_versions_live (\d+)", call("GET", "/metrics")).group(1))


try:
    wait_until_ready(base)
    scene = json.load(open(sample))
    moved = json.loads(json.dumps(scene))
    moved["objects"][0]["box"]["center"][0] += 0.1
    contents = [json.dumps(scene).encode(), json.dumps(moved).encode()]
    print(f"ready: RSS {rss_kb() / 1024:.1f} MiB, live versions {live_versions()}")
    call("PUT", "/v1/scenes/live", contents[0])
    print(f"one live scene: RSS {rss_kb() / 1024:.1f} MiB, live versions {live_versions()}")
    started = time.monotonic()
    for i in range(count):
        call("PUT", "/v1/scenes/live", contents[i % 2])
        if (i + 1) % (count // 4) == 0:
            print(f"after {i + 1} replacements: RSS {rss_kb() / 1024:.1f} MiB, live versions {live_versions()}")
    seconds = time.monotonic() - started
    floor = subprocess.Popen([floor_binary, "16"], stdout=subprocess.PIPE)
    try:
        floor_base = f"http://127.0.0.1:{int(floor.stdout.readline().decode().split()[-1])}"
        started = time.monotonic()
        for i in range(count):
            call("PUT", "/v1/scenes/live", contents[i % 2], at=floor_base)
        floor_seconds = time.monotonic() - started
    finally:
        floor.terminate()
        floor.wait(timeout=10)
    print(f"{count} replacements in {seconds:.2f} s ({1000 * seconds / count:.2f} ms each, one client, sequential); "
          f"the floor took {1000 * floor_seconds / count:.2f} ms per PUT of the same body "
          f"(graft {seconds / floor_seconds:.1f}x the floor)")
finally:
    server.terminate()
    server.wait(timeout=10)
