"""What the deployment tests share: reading the Dockerfile and compose's
variables, and plain HTTP with the standard library."""
import json
import re
import shlex
import socket
import time
import urllib.error
import urllib.request


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dockerfile_stages(path):
    """Stage name -> list of (instruction, argument text), continuation lines joined."""
    stages, current = {}, None
    with open(path) as f:
        text = f.read().replace("\\\n", " ")
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        instruction, _, rest = line.partition(" ")
        instruction = instruction.upper()
        if instruction == "FROM":
            m = re.match(r"(\S+)(?:\s+AS\s+(\S+))?", rest, re.IGNORECASE)
            current = m.group(2) or m.group(1)
            stages[current] = [("FROM", m.group(1))]
        elif current:
            stages[current].append((instruction, rest.strip()))
    return stages


def stage_chain(stages, name):
    """The instructions of a stage, its FROM ancestors' first."""
    out = []
    while name in stages:
        out = stages[name][1:] + out
        name = stages[name][0][1]
    return out


def env_of(instructions):
    """The ENV a stage's instructions set."""
    env = {}
    for instruction, rest in instructions:
        if instruction == "ENV":
            for item in shlex.split(rest):
                key, _, value = item.partition("=")
                env[key] = value
    return env


# What the test exports before `compose up`: compose refuses to start without it.
GIVEN = {"GRAFT_API_KEYS": "deploy-test-key-1,deploy-test-key-2"}


def compose_value(text):
    """Compose's ${VAR:-default} with the variable unset, as a fresh shell has it,
    and ${VAR:?message} (a required variable) with the value the test gives."""
    text = re.sub(r"\$\{[A-Za-z_][A-Za-z0-9_]*:-([^}]*)\}", r"\1", str(text))
    return re.sub(r"\$\{([A-Za-z_][A-Za-z0-9_]*):\?[^}]*\}", lambda m: GIVEN[m.group(1)], text)


def http_get(url, timeout=5):
    try:
        with urllib.request.urlopen(url, timeout=timeout) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def http_post_json(url, body, timeout=30, key=None):
    headers = {"Content-Type": "application/json"}
    if key:
        headers["Authorization"] = "Bearer " + key
    request = urllib.request.Request(url, data=json.dumps(body).encode(), headers=headers)
    try:
        with urllib.request.urlopen(request, timeout=timeout) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


def wait_for(url, status=200, seconds=30):
    deadline = time.time() + seconds
    last = None
    while time.time() < deadline:
        try:
            last = http_get(url, timeout=2)[0]
            if last == status:
                return True
        except (urllib.error.URLError, ConnectionError, socket.timeout):
            pass
        time.sleep(0.1)
    raise AssertionError(f"{url} did not answer {status} within {seconds}s (last: {last})")


# Seconds beyond the drain before a stop may kill the server: the last
# replies' writes and the process's exit.
DRAIN_MARGIN_S = 5


def drain_s(effective):
    """How long the server may take to stop after SIGTERM, from its effective
    settings (graft-server --print-config): its drain settings where it has
    them, else the longest model call, which an answer in flight waits for."""
    server = effective["server"]
    if "drain_timeout_s" in server:
        return server.get("drain_grace_s", 0) + server["drain_timeout_s"]
    return effective["model"]["timeout_s"]


def duration_s(text):
    """Compose's durations ("75s", "1m30s") in seconds."""
    units = {"h": 3600, "m": 60, "s": 1, "ms": 0.001}
    parts = re.findall(r"(\d+(?:\.\d+)?)(ms|h|m|s)", str(text))
    if not parts or "".join(n + u for n, u in parts) != str(text):
        raise ValueError(f"not a compose duration: {text!r}")
    return sum(float(n) * units[u] for n, u in parts)
