"""graft_client's transport against stub HTTP/1.1 servers that answer as graft-server does when
it is busy or loading: the retries of 429 and 503 after Retry-After and their bounds, the error
classes, one kept connection (and a new one when the server has closed it), and the
GRAFT_URL / GRAFT_API_KEY defaults."""

import http.server
import json
import os
import socket
import threading
import time
import unittest
from typing import List, Optional, Tuple

from graft_client import (GraftClient, GraftError, RateLimitError, TransportError, UnavailableError,
                          UpstreamError)


class Stub(http.server.BaseHTTPRequestHandler):
    """Answers each request with the next (status, Retry-After) of `replies`, then 200. Records
    each request's client port and Authorization header."""

    protocol_version = "HTTP/1.1"  # keep-alive, as graft-server
    replies: List[Tuple[int, Optional[str]]] = []
    seen: List[Tuple[int, Optional[str], str]] = []
    close_after_reply = False  # close the connection after each reply, without saying so

    def answer(self) -> None:
        length = int(self.headers.get("Content-Length") or 0)
        self.rfile.read(length)
        type(self).seen.append((self.client_address[1], self.headers.get("Authorization"), self.path))
        status, wait = type(self).replies.pop(0) if type(self).replies else (200, None)
        if status == 200:
            body = {"status": "ok"}
        else:
            body = {"error": {"code": status, "type": "rate_limit_error" if status == 429 else "unavailable_error",
                              "message": "busy", "details": {}}}
        data = json.dumps(body).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.send_header("X-Request-Id", f"stub-{len(type(self).seen)}")
        if wait is not None:
            self.send_header("Retry-After", wait)
        self.end_headers()
        self.wfile.write(data)
        self.wfile.flush()
        if type(self).close_after_reply:
            self.close_connection = True

    do_GET = do_POST = answer  # noqa: N815 (http.server's names)

    def log_message(self, *args) -> None:
        pass


class Transport(unittest.TestCase):
    def serve(self, replies: List[Tuple[int, Optional[str]]], close_after_reply: bool = False) -> str:
        Stub.replies, Stub.seen, Stub.close_after_reply = list(replies), [], close_after_reply
        stub = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Stub)
        stub.daemon_threads = True
        threading.Thread(target=stub.serve_forever, daemon=True).start()
        self.addCleanup(stub.server_close)
        self.addCleanup(stub.shutdown)
        return f"http://127.0.0.1:{stub.server_address[1]}"

    def client(self, *args, **kwargs) -> GraftClient:
        graft = GraftClient(*args, **kwargs)
        self.addCleanup(graft.close)
        return graft

    def connections(self) -> int:
        return len({port for port, _, _ in Stub.seen})

    def test_a_loading_server_is_retried_until_it_answers(self) -> None:
        graft = self.client(self.serve([(503, "0")] * 3), max_retries=5)
        self.assertEqual(graft.health(), {"status": "ok"})
        self.assertEqual(len(Stub.seen), 4)

    def test_a_busy_model_is_retried_after_retry_after(self) -> None:
        graft = self.client(self.serve([(429, "1"), (429, "0")]), max_retries=3)
        started = time.monotonic()
        self.assertEqual(graft.answer("apartment", "How many chair(s) are in this room?"), {"status": "ok"})
        self.assertGreaterEqual(time.monotonic() - started, 1.0, "the server's Retry-After was waited")
        self.assertEqual([path for _, _, path in Stub.seen], ["/v1/answer"] * 3)

    def test_the_retries_end_with_the_error_and_its_request_id(self) -> None:
        graft = self.client(self.serve([(429, "0")] * 10), max_retries=2)
        with self.assertRaises(RateLimitError) as caught:
            graft.health()
        self.assertIsInstance(caught.exception, GraftError)
        self.assertEqual((caught.exception.status, caught.exception.retry_after), (429, 0.0))
        self.assertEqual(caught.exception.request_id, "stub-3")
        self.assertEqual(len(Stub.seen), 3)

    def test_a_wait_beyond_the_bound_is_not_waited(self) -> None:
        graft = self.client(self.serve([(503, "120")]), max_retries=5, max_retry_wait_s=10)
        started = time.monotonic()
        with self.assertRaises(UnavailableError) as caught:
            graft.health()
        self.assertLess(time.monotonic() - started, 10)
        self.assertEqual(caught.exception.retry_after, 120.0)
        self.assertEqual(len(Stub.seen), 1)

    def test_without_retry_after_the_wait_doubles(self) -> None:
        graft = self.client(self.serve([(503, None)] * 3), max_retries=3, retry_wait_s=0.2)
        started = time.monotonic()
        self.assertEqual(graft.health(), {"status": "ok"})
        self.assertGreaterEqual(time.monotonic() - started, 0.2 + 0.4 + 0.8)

    def test_other_errors_are_not_retried(self) -> None:
        graft = self.client(self.serve([(502, None)]), max_retries=5)
        with self.assertRaises(UpstreamError):
            graft.health()
        self.assertEqual(len(Stub.seen), 1)

    def test_one_connection_is_kept_and_closed(self) -> None:
        url = self.serve([])
        with GraftClient(url) as graft:
            for _ in range(5):
                graft.health()
            self.assertEqual(self.connections(), 1)
        graft.health()  # after close(), a new connection
        graft.close()
        self.assertEqual(self.connections(), 2)

    def test_a_connection_the_server_closed_is_replaced(self) -> None:
        graft = self.client(self.serve([], close_after_reply=True))
        for _ in range(3):
            self.assertEqual(graft.health(), {"status": "ok"})
        self.assertEqual(len(Stub.seen), 3, "each request reached the server once")
        self.assertEqual(self.connections(), 3)

    def test_a_refused_connection_is_a_transport_error(self) -> None:
        with socket.socket() as s:  # a port nothing listens on: bound, never listening
            s.bind(("127.0.0.1", 0))
            graft = self.client(f"http://127.0.0.1:{s.getsockname()[1]}", max_retries=0, timeout_s=5)
            with self.assertRaises(TransportError) as caught:
                graft.health()
        self.assertEqual((caught.exception.status, caught.exception.type), (0, "transport_error"))

    def test_the_environment_gives_the_defaults(self) -> None:
        url = self.serve([])
        saved = {name: os.environ.get(name) for name in ("GRAFT_URL", "GRAFT_API_KEY")}
        os.environ.update({"GRAFT_URL": url + "/", "GRAFT_API_KEY": "from-env"})
        try:
            self.client().health()
            self.client(api_key="given").health()
        finally:
            for name, value in saved.items():
                if value is None:
                    os.environ.pop(name, None)
                else:
                    os.environ[name] = value
        self.assertEqual([auth for _, auth, _ in Stub.seen], ["Bearer from-env", "Bearer given"])

    def test_a_base_url_path_prefixes_every_route(self) -> None:
        graft = self.client(self.serve([]) + "/graft/")
        graft.health()
        self.assertEqual(Stub.seen[0][2], "/graft/health")
        with self.assertRaises(ValueError):
            GraftClient("localhost:8080")


if __name__ == "__main__":
    unittest.main()
