"""Shared by the bench/load scripts: wait for a started graft-server to load its scenes."""
import time
import urllib.request


def wait_until_ready(base, timeout_s=120):
    """Polls GET /ready until 200 (it needs no key); raises after timeout_s."""
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            with urllib.request.urlopen(base + "/ready", timeout=5):
                return
        except Exception:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.05)
