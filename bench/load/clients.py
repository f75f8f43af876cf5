#!/usr/bin/env python3
"""Load-test clients that wrk cannot be: connections that sit idle, fresh
connections timed one by one, many concurrent /v1/answer calls, and clients
that trickle their request. Used by bench/load/scale.sh; standard library only.

  clients.py idle PORT N            open N keep-alive connections (one GET /health each),
                                    print "ready", hold them until SIGTERM, then print how
                                    many the server closed
  clients.py fresh PORT N           N new connections one after another, one GET /health
                                    each: connect-to-reply ms, p50/p99/max
  clients.py answers PORT N BODY    N concurrent POST /v1/answer with BODY (JSON): count per
                                    status, latency per status, Retry-After seen
  clients.py trickle PORT N GAP_S   N connections sending a request one byte per GAP_S,
                                    reconnecting after each refusal, until SIGTERM
"""
import http.client
import json
import signal
import socket
import sys
import threading
import time

HOST = "127.0.0.1"


def percentile(values, p):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(p / 100.0 * (len(values) - 1))))] if values else float("nan")


def wait_for_term():
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    while not stop.is_set():
        stop.wait(0.2)


def idle(port, n):
    conns = []
    for _ in range(n):
        s = socket.create_connection((HOST, port))
        s.sendall(b"GET /health HTTP/1.1\r\nHost: bench\r\n\r\n")
        data = b""
        while b"\r\n\r\n" not in data or not data.rstrip().endswith(b"}"):
            chunk = s.recv(4096)
            if not chunk:
                break
            data += chunk
        if not data.startswith(b"HTTP/1.1 200"):
            sys.exit("idle connection got no 200: %r" % data[:80])
        s.setblocking(False)
        conns.append(s)
    print("ready", flush=True)
    wait_for_term()
    closed = 0
    for s in conns:
        try:
            closed += s.recv(1) == b""
        except BlockingIOError:
            pass
        except OSError:
            closed += 1
    print("idle connections closed by the server: %d of %d" % (closed, n), flush=True)


def fresh(port, n):
    times = []
    for _ in range(n):
        start = time.perf_counter()
        c = http.client.HTTPConnection(HOST, port, timeout=30)
        c.request("GET", "/health")
        r = c.getresponse()
        r.read()
        times.append((time.perf_counter() - start) * 1000)
        if r.status != 200:
            sys.exit("fresh connection got %d" % r.status)
        c.close()
        time.sleep(0.02)
    print("fresh connection, first request: p50 %.2f ms, p99 %.2f ms, max %.2f ms (%d)"
          % (percentile(times, 50), percentile(times, 99), max(times), n), flush=True)


def answers(port, n, body):
    results = [None] * n
    start_gate = threading.Barrier(n)

    def call(i):
        start_gate.wait()
        start = time.perf_counter()
        try:
            c = http.client.HTTPConnection(HOST, port, timeout=120)
            c.request("POST", "/v1/answer", body=body, headers={"Content-Type": "application/json"})
            r = c.getresponse()
            r.read()
            results[i] = (r.status, (time.perf_counter() - start) * 1000, r.getheader("Retry-After"))
        except Exception as e:  # a lost answer is a result too
            results[i] = ("lost: %s" % type(e).__name__, (time.perf_counter() - start) * 1000, None)

    threads = [threading.Thread(target=call, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    by_status = {}
    for status, ms, retry_after in results:
        by_status.setdefault(status, []).append((ms, retry_after))
    for status, items in sorted(by_status.items(), key=lambda kv: str(kv[0])):
        ms = [m for m, _ in items]
        after = sorted({a for _, a in items if a})
        print("answers %s: %d, latency min %.0f ms, p50 %.0f ms, max %.0f ms%s"
              % (status, len(items), min(ms), percentile(ms, 50), max(ms),
                 ", Retry-After " + "/".join(after) if after else ""), flush=True)


def trickle(port, n, gap):
    request = b"GET /health HTTP/1.1\r\nHost: bench\r\nX-Slow: " + b"a" * 64 + b"\r\n\r\n"
    stop = threading.Event()
    refused = [0]

    def one():
        while not stop.is_set():
            try:
                s = socket.create_connection((HOST, port))
                for b in request:
                    if stop.is_set():
                        break
                    s.sendall(bytes([b]))
                    time.sleep(gap)
                refused[0] += 1
                s.close()
            except OSError:
                refused[0] += 1
                time.sleep(gap)

    threads = [threading.Thread(target=one, daemon=True) for _ in range(n)]
    for t in threads:
        t.start()
    print("ready", flush=True)
    wait_for_term()
    stop.set()
    print("trickling connections cut off by the server: %d" % refused[0], flush=True)


def main():
    mode, port, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    if mode == "idle":
        idle(port, n)
    elif mode == "fresh":
        fresh(port, n)
    elif mode == "answers":
        answers(port, n, sys.argv[4].encode())
    elif mode == "trickle":
        trickle(port, n, float(sys.argv[4]))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
