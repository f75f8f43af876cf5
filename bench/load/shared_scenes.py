#!/usr/bin/env python3
"""Live scenes shared through Redis (live.store redis): starts Debian's redis-server on a free
loopback port, three graft-server replicas on it and one with live.store local, then measures

  * propagation: from a PUT's reply on replica A to replicas B and C serving that version
    (each polled with GET /v1/scenes/{id}; p50/p99 over N PUTs, rotating the writing replica);
  * PUT cost: the same N PUTs (the sample apartment, 35 objects, 231 frames) against `local`;
  * reconvergence: Redis killed (SIGKILL) and started again on its append-only file; the time
    from its restart until every replica reports graft_scene_store_up 1 and takes a write;
  * memory per stored scene: Redis's used_memory over M distinct stored scenes;
  * order: every version a replica served for the scene, in the order seen, never went back.

    python3 bench/load/shared_scenes.py BUILD_DIR [N] [M]
"""
import json
import os
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

build = sys.argv[1]
count = int(sys.argv[2]) if len(sys.argv) > 2 else 200
stored = int(sys.argv[3]) if len(sys.argv) > 3 else 100
binary = os.path.join(build, "server", "graft-server")
repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sample = os.path.join(repo, "data", "sample", "apartment", "scene.json")
work = tempfile.mkdtemp(prefix="graft-shared-bench-")
processes = []


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


redis_port = free_port()


def start_redis():
    redis = subprocess.Popen(["redis-server", "--port", str(redis_port), "--bind", "127.0.0.1", "--dir", work,
                              "--appendonly", "yes", "--appendfsync", "always", "--save", ""],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    while True:
        try:
            socket.create_connection(("127.0.0.1", redis_port), timeout=1).close()
            return redis
        except OSError:
            time.sleep(0.005)


def start_graft(name, store):
    data_dir = os.path.join(work, name)
    server = subprocess.Popen([binary, "--config", os.path.join(repo, "config", "graft.json"), "--scenes", sample,
                               "--port", "0", "--set", f"live.data_dir={data_dir}", "--set", "server.access_log=false",
                               "--set", f"live.store={store}", "--set", f"live.redis_url=redis://127.0.0.1:{redis_port}/0",
                               "--set", "live.max_scene_bytes=536870912", "--set", "live.reconnect_max_s=0.2"],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                              env={**os.environ, "GRAFT_ADMIN_KEYS": "bench-admin"})
    processes.append(server)
    base = f"http://127.0.0.1:{int(server.stdout.readline().decode().rsplit(':', 1)[1])}"
    while True:
        try:
            call("GET", base + "/ready")
            return base
        except Exception:
            time.sleep(0.02)


def call(method, url, body=None):
    request = urllib.request.Request(url, data=body, method=method,
                                     headers={"Authorization": "Bearer bench-admin", "Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=60) as reply:
        return json.loads(reply.read())


def served_version(base, scene):
    try:
        return call("GET", f"{base}/v1/scenes/{scene}")["version"]
    except urllib.error.HTTPError:
        return ""


def percentile(values, p):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(p / 100 * (len(ordered) - 1))))]


def redis_memory():
    info = subprocess.run(["redis-cli", "-p", str(redis_port), "info", "memory"], capture_output=True, text=True).stdout
    return int(next(line.split(":")[1] for line in info.splitlines() if line.startswith("used_memory:")))


redis = start_redis()
try:
    replicas = [start_graft(name, "redis") for name in ("a", "b", "c")]
    local = start_graft("local", "local")
    scene = json.load(open(sample))
    moved = json.loads(json.dumps(scene))
    moved["objects"][0]["box"]["center"][0] += 0.25
    bodies = [json.dumps(scene).encode(), json.dumps(moved).encode()]

    propagation, put_redis, put_local = [], [], []
    for i in range(count):
        writer = replicas[i % 3]
        started = time.perf_counter()
        version = call("PUT", f"{writer}/v1/scenes/bench", bodies[i % 2])["scene_version"]
        replied = time.perf_counter()
        put_redis.append(replied - started)
        for other in replicas:
            if other == writer:
                continue
            while served_version(other, "bench") != version:
                pass
            propagation.append(time.perf_counter() - replied)
        started = time.perf_counter()
        call("PUT", f"{local}/v1/scenes/bench", bodies[i % 2])
        put_local.append(time.perf_counter() - started)

    # Order: poll every replica while one writer replaces the scene; counters never go back.
    seen = {base: [] for base in replicas}
    out_of_order = 0
    for i in range(100):
        call("PUT", f"{replicas[i % 3]}/v1/scenes/bench", bodies[i % 2])
        for base in replicas:
            version = served_version(base, "bench")
            if seen[base] and int(version.split("-")[0]) < int(seen[base][-1].split("-")[0]):
                out_of_order += 1
            seen[base].append(version)

    before = redis_memory()
    for i in range(stored):
        call("PUT", f"{replicas[i % 3]}/v1/scenes/stored-{i}", bodies[i % 2])
    per_scene = (redis_memory() - before) / stored

    redis.send_signal(signal.SIGKILL)
    redis.wait()
    time.sleep(0.5)
    restarted = time.perf_counter()
    redis = start_redis()
    for base in replicas:
        while True:
            try:
                call("PUT", f"{base}/v1/scenes/after-restart", bodies[0])
                break
            except urllib.error.HTTPError as e:
                if e.code != 503:
                    raise
                time.sleep(0.005)
    reconverged = time.perf_counter() - restarted
    lost = sum(1 for i in range(stored) for base in replicas if not served_version(base, f"stored-{i}"))

    ms = lambda s: f"{s * 1000:.1f} ms"
    print(f"propagation over {len(propagation)} (PUT reply -> another replica serving it): "
          f"p50 {ms(percentile(propagation, 50))}, p99 {ms(percentile(propagation, 99))}, max {ms(max(propagation))}")
    print(f"PUT (sample apartment, {len(bodies[0])} bytes): redis p50 {ms(percentile(put_redis, 50))} "
          f"mean {ms(statistics.mean(put_redis))}; local p50 {ms(percentile(put_local, 50))} "
          f"mean {ms(statistics.mean(put_local))}; ratio of means {statistics.mean(put_redis) / statistics.mean(put_local):.2f}")
    print(f"reconvergence after a Redis restart (all 3 take a write): {ms(reconverged)}")
    print(f"Redis memory per stored scene: {per_scene / 1024:.0f} KiB (body {len(bodies[0]) / 1024:.0f} KiB)")
    print(f"out-of-order versions seen: {out_of_order}; stored scenes missing on a replica after the restart: {lost}")
finally:
    for process in processes:
        process.terminate()
    for process in processes:
        process.wait()
    redis.terminate()
    redis.wait()
    shutil.rmtree(work, ignore_errors=True)
