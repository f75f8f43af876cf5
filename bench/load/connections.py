#!/usr/bin/env python3
"""Many connections at once: graft-server's event loop against Debian's nginx
serving a static JSON body (the floor), same run, same clients. Standard
library only; wrk drives the tool calls.

  bench/load/connections.py [--build DIR] [--idle 10000] [--held 1000]
                            [--fresh 200] [--duration 5]

Per server:
  base    wrk -t2 -c8 tool calls (POST /v1/scenes/apartment/tools/distance), and
          --fresh new connections one after another, each timed to its first reply
  (a)     --idle keep-alive connections held (one request each, then silent):
          fresh connections' first request p50/p99, the same wrk run, RSS
  (b)     --held clients trickling their request head one byte per second
          (reconnecting when cut off): fresh p50/p99, wrk
  (c)     --held slow readers of a BEV PNG (request sent, reply never read,
          1 KiB receive buffer): fresh p50/p99, wrk
  (d)     graft-server VmRSS growth per 1,000 idle connections

The held connections live in a child process (`connections.py hold ...`), so
the fresh-connection timings and wrk compete with them only through the server.
"""
import argparse
import json
import os
import re
import resource
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

from clients import percentile  # bench/load/clients.py, beside this file

HOST = "127.0.0.1"
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL_PATH = "/v1/scenes/apartment/tools/distance"
BEV_PATH = "/v1/scenes/apartment/bev/relative-direction"
BEV_BODY = b'{"standing": "sofa", "facing": "tv", "target": "stove", "width": 2048, "height": 2048}'
# Bit flags of poll(2) meaning the peer is gone.
GONE = select.POLLHUP | select.POLLERR | getattr(select, "POLLRDHUP", 0x2000)


def raise_nofile():
    _, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (hard, hard))
    return hard


def read_response(sock):
    """Reads one HTTP response (Content-Length framed); returns its status."""
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(65536)
        if not chunk:
            raise ConnectionError("closed before the head")
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    length = int(re.search(rb"(?i)content-length:\s*(\d+)", head).group(1))
    while len(body) < length:
        chunk = sock.recv(65536)
        if not chunk:
            raise ConnectionError("closed inside the body")
        body += chunk
    return int(head.split(b" ", 2)[1])


def close_now(sock):
    # RST instead of FIN: no TIME_WAIT, so 10,000 connections twice fit the ephemeral ports.
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, b"\x01\x00\x00\x00\x00\x00\x00\x00")
    sock.close()


# ---- the holder (child process) ------------------------------------------------------------

def hold(port, mode, n, request):
    """Keeps n connections of one kind open until SIGTERM; prints 'ready', then a count of the
    ones the server closed (idle) or cut off (trickle, slowread: those are reopened)."""
    raise_nofile()
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    poller = select.poll()
    conns = {}  # fd -> [socket, bytes sent]

    def open_one():
        s = socket.socket()
        if mode == "slowread":
            s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1024)
        s.connect((HOST, port))
        if mode == "idle":
            s.sendall(request)
            if read_response(s) != 200:
                sys.exit("idle connection got no 200")
        elif mode == "slowread":
            s.sendall(request)
        s.setblocking(False)
        conns[s.fileno()] = [s, 0]
        poller.register(s.fileno(), GONE)

    for _ in range(n):
        open_one()
    print("ready", flush=True)
    cut = 0
    next_byte = time.monotonic()
    while not stop:
        for fd, _ in poller.poll(200):
            poller.unregister(fd)
            conns.pop(fd)[0].close()
            cut += 1
            if mode != "idle" and not stop:
                open_one()
        if mode == "trickle" and time.monotonic() >= next_byte:
            next_byte += 1.0
            for entry in list(conns.values()):
                s, sent = entry
                if sent < len(request) - 1:  # never the last byte: the head stays incomplete
                    try:
                        s.send(request[sent:sent + 1])
                        entry[1] += 1
                    except OSError:
                        pass  # the poll reports it
    print("closed by the server: %d" % cut, flush=True)
    for s, _ in conns.values():
        close_now(s)


# ---- the driver ---------------------------------------------------------------------------

class Holder:
    def __init__(self, port, mode, n, request):
        self.proc = subprocess.Popen(
            ["nice", sys.executable, os.path.abspath(__file__), "hold", str(port), mode, str(n)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=False)
        self.proc.stdin.write(request)
        self.proc.stdin.close()
        line = self.proc.stdout.readline()
        if line.strip() != b"ready":
            raise RuntimeError("holder %s did not get ready: %r" % (mode, line))

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        out = self.proc.stdout.read().decode()
        self.proc.wait()
        return int(re.search(r"closed by the server: (\d+)", out).group(1))


def fresh(port, n):
    """n new connections one after another, one GET /health each: (p50, p99) ms, connect to reply."""
    times = []
    for _ in range(n):
        start = time.perf_counter()
        s = socket.create_connection((HOST, port), timeout=30)
        s.sendall(b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
        status = read_response(s)
        times.append((time.perf_counter() - start) * 1000)
        close_now(s)
        if status != 200:
            sys.exit("fresh connection got %d" % status)
        time.sleep(0.005)
    return percentile(times, 50), percentile(times, 99)


def wrk(port, duration):
    out = subprocess.run(
        ["nice", "wrk", "-t2", "-c8", "-d%ds" % duration, "--timeout", "5s", "-s",
         os.path.join(REPO, "bench/load/post_distance.lua"), "http://%s:%d" % (HOST, port)],
        env=dict(os.environ, SCENE="apartment", CLASS_A="sofa", CLASS_B="tv"),
        capture_output=True, text=True, check=True).stdout
    rps = float(re.search(r"Requests/sec:\s*([\d.]+)", out).group(1))
    bad = int(re.search(r"non-200 replies: (\d+)", out).group(1))
    errors = re.search(r"Socket errors: (.*)", out)
    if bad or errors:
        print("  wrk: %d non-200, socket errors: %s" % (bad, errors.group(1) if errors else "none"))
    return rps


def settle(pid):
    """Waits until the server has used under 20 ms of CPU in half a second (the held
    connections' own work, such as the BEV renders, is done), at most 60 s."""
    def cpu():
        with open("/proc/%d/stat" % pid) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    deadline = time.monotonic() + 60
    before = cpu()
    while time.monotonic() < deadline:
        time.sleep(0.5)
        now = cpu()
        if now - before < 0.02:
            return
        before = now


def unsent(port):
    """(server sockets with bytes not yet taken by their reader, those bytes in KB), from ss."""
    out = subprocess.run(["ss", "-tnH", "state", "established", "sport", "= :%d" % port],
                         capture_output=True, text=True).stdout
    queued = [int(line.split()[1]) for line in out.splitlines() if line.split() and int(line.split()[1]) > 0]
    return len(queued), sum(queued) / 1024.0


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        return int(re.search(r"VmRSS:\s*(\d+)", f.read()).group(1))


def wait_listening(proc, out_path):
    for _ in range(600):
        with open(out_path) as f:
            m = re.search(r"listening on \S*:(\d+)", f.read())
        if m:
            return int(m.group(1))
        if proc.poll() is not None:
            break
        time.sleep(0.1)
    proc.kill()
    sys.exit("graft-server did not start; see %s" % out_path)


def start_graft(build, work, args):
    cap = str(args.idle + 2 * args.held + 1000)
    out = os.path.join(work, "graft.out")
    proc = subprocess.Popen(
        ["nice", os.path.join(build, "server/graft-server"), "--config", os.path.join(REPO, "config/graft.json"),
         "--host", HOST, "--port", "0", "--scenes", os.path.join(REPO, "data/sample"),
         "--set", "server.keep_alive_timeout_s=600", "--set", "server.write_timeout_s=600", "--set", "server.keep_alive_max_count=100000",
         "--set", "server.max_connections=" + cap, "--set", "server.max_connections_per_address=" + cap,
         "--set", "server.access_log=false"],
        stdout=open(out, "w"), stderr=open(os.path.join(work, "graft.err"), "w"))
    port = wait_listening(proc, out)
    for _ in range(300):
        try:
            urllib.request.urlopen("http://%s:%d/ready" % (HOST, port), timeout=5).read()
            return proc, port
        except OSError:
            time.sleep(0.1)
    proc.kill()
    sys.exit("graft-server never got ready")


def start_nginx(work, png, tool_reply, args):
    """nginx on a free loopback port: the tool path answers the JSON body, /bev.png the PNG."""
    probe = socket.socket()
    probe.bind((HOST, 0))
    port = probe.getsockname()[1]
    probe.close()
    with open(os.path.join(work, "bev.png"), "wb") as f:
        f.write(png)
    conf = os.path.join(work, "nginx.conf")
    with open(conf, "w") as f:
        f.write("""
worker_processes 2;
worker_rlimit_nofile %(files)d;
daemon off;
pid %(work)s/nginx.pid;
error_log %(work)s/nginx.err warn;
events { worker_connections %(files)d; }
http {
  access_log off;
  client_body_temp_path %(work)s/body; proxy_temp_path %(work)s/proxy; fastcgi_temp_path %(work)s/fcgi;
  uwsgi_temp_path %(work)s/uwsgi; scgi_temp_path %(work)s/scgi;
  keepalive_timeout 600s; send_timeout 600s; keepalive_requests 100000;
  server {
    listen %(host)s:%(port)d backlog=4096;
    location = /bev.png { types { } default_type image/png; alias %(work)s/bev.png; }
    location / { default_type application/json; return 200 '%(reply)s'; }
  }
}
""" % dict(files=args.idle + 2 * args.held + 2000, work=work, host=HOST, port=port,
           reply=tool_reply.replace("'", "\\'")))
    proc = subprocess.Popen(["nice", shutil.which("nginx") or "/usr/sbin/nginx", "-p", work, "-c", conf],
                            stderr=open(os.path.join(work, "nginx.stderr"), "w"))
    for _ in range(100):
        try:
            socket.create_connection((HOST, port), timeout=1).close()
            return proc, port
        except OSError:
            time.sleep(0.1)
    proc.kill()
    sys.exit("nginx did not start; see %s/nginx.err" % work)


def measure(name, port, pid, args, bev_request):
    row = {"server": name}
    print("%s: base" % name, flush=True)
    row["base_rps"] = wrk(port, args.duration)
    row["base_fresh"] = fresh(port, args.fresh)
    rss_before = rss_kb(pid) if pid else None
    print("%s: (a) %d idle" % (name, args.idle), flush=True)
    held = Holder(port, "idle", args.idle, b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
    if pid:
        row["rss_per_1000_kb"] = (rss_kb(pid) - rss_before) * 1000.0 / args.idle
        row["rss_mb"] = (rss_before / 1024.0, rss_kb(pid) / 1024.0)
    row["a_fresh"] = fresh(port, args.fresh)
    row["a_rps"] = wrk(port, args.duration)
    row["a_closed"] = held.stop()
    print("%s: (b) %d trickling" % (name, args.held), flush=True)
    held = Holder(port, "trickle", args.held,
                  b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + b"a" * 64 + b"\r\n\r\n")
    settle(pid) if pid else time.sleep(2)
    row["b_fresh"] = fresh(port, args.fresh)
    row["b_rps"] = wrk(port, args.duration)
    row["b_cut"] = held.stop()
    print("%s: (c) %d slow PNG readers" % (name, args.held), flush=True)
    held = Holder(port, "slowread", args.held, bev_request)
    settle(pid) if pid else time.sleep(2)
    row["c_unsent"] = unsent(port)
    row["c_fresh"] = fresh(port, args.fresh)
    row["c_rps"] = wrk(port, args.duration)
    row["c_cut"] = held.stop()
    return row


def stop(proc):
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(timeout=70)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def table(rows, args):
    def f(pair):
        return "%.2f / %.2f" % pair
    print("\nmachine: %d cores, load average %s" % (os.cpu_count(), open("/proc/loadavg").read().split()[:3]))
    print("| server | wrk -c8 req/s: alone | (a) +%d idle | (b) +%d trickling | (c) +%d slow PNG readers |"
          % (args.idle, args.held, args.held))
    print("| --- | --- | --- | --- | --- |")
    for r in rows:
        print("| %s | %.0f | %.0f (%+.0f %%) | %.0f (%+.0f %%) | %.0f (%+.0f %%) |" % (
            r["server"], r["base_rps"], r["a_rps"], 100 * (r["a_rps"] / r["base_rps"] - 1),
            r["b_rps"], 100 * (r["b_rps"] / r["base_rps"] - 1), r["c_rps"], 100 * (r["c_rps"] / r["base_rps"] - 1)))
    print("\n| server | fresh p50 / p99 ms: alone | (a) idle | (b) trickling | (c) slow readers | closed or cut off by the server (a/b/c) |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print("| %s | %s | %s | %s | %s | %d / %d / %d |" % (r["server"], f(r["base_fresh"]), f(r["a_fresh"]), f(r["b_fresh"]), f(r["c_fresh"]),
                                                       r["a_closed"], r["b_cut"], r["c_cut"]))
    for r in rows:
        print("%s: (c) %d sockets with unsent bytes in the kernel, %.0f KB" % ((r["server"],) + r["c_unsent"]))
    g = rows[0]
    print("\ngraft-server RSS: %.1f MB -> %.1f MB with %d idle: %.0f KB per 1,000 idle connections"
          % (g["rss_mb"][0], g["rss_mb"][1], args.idle, g["rss_per_1000_kb"]))
    print("fresh p99 graft / nginx: (a) %.1fx, (b) %.1fx, (c) %.1fx" % tuple(
        rows[0][k][1] / rows[1][k][1] for k in ("a_fresh", "b_fresh", "c_fresh")))


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "hold":
        hold(int(sys.argv[2]), sys.argv[3], int(sys.argv[4]), sys.stdin.buffer.read())
        return
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(REPO, "build"))
    p.add_argument("--idle", type=int, default=10000)
    p.add_argument("--held", type=int, default=1000)
    p.add_argument("--fresh", type=int, default=200)
    p.add_argument("--duration", type=int, default=5)
    args = p.parse_args()
    files = raise_nofile()
    if files < args.idle + 2000:
        sys.exit("RLIMIT_NOFILE hard limit %d is too low for --idle %d" % (files, args.idle))
    if not shutil.which("wrk"):
        sys.exit("wrk is not installed (apt-get install wrk)")
    if not (shutil.which("nginx") or os.path.exists("/usr/sbin/nginx")):
        sys.exit("nginx is not installed (apt-get install nginx-light)")
    work = tempfile.mkdtemp(prefix="graft-connections-")
    os.chmod(work, 0o755)  # nginx workers run as nobody and must read bev.png
    rows = []
    graft, port = start_graft(args.build, work, args)
    try:
        base = "http://%s:%d" % (HOST, port)
        tool_reply = urllib.request.urlopen(urllib.request.Request(
            base + TOOL_PATH, data=b'{"class_a": "sofa", "class_b": "tv"}',
            headers={"Content-Type": "application/json"})).read().decode()
        png = urllib.request.urlopen(urllib.request.Request(
            base + BEV_PATH, data=BEV_BODY, headers={"Content-Type": "application/json", "Accept": "image/png"})).read()
        bev = (b"POST %s HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nAccept: image/png\r\n"
               b"Content-Length: %d\r\n\r\n%s" % (BEV_PATH.encode(), len(BEV_BODY), BEV_BODY))
        rows.append(measure("graft-server", port, graft.pid, args, bev))
    finally:
        stop(graft)
    nginx, port = start_nginx(work, png, tool_reply, args)
    try:
        rows.append(measure("nginx", port, None, args, b"GET /bev.png HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"))
    finally:
        stop(nginx)
    print("PNG: %d bytes; tool reply: %s" % (len(png), tool_reply[:80]))
    table(rows, args)
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
