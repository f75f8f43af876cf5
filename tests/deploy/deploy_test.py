#!/usr/bin/env python3
"""Checks the container and Kubernetes set-up against the real binaries.

Where a Docker engine answers (`docker info`), the compose stack's CPU profile
is built and started and GraFT is asked a question through it. Where none does
(the usual case here), the test checks what it can without one:
  * the runtime stage of docker/Dockerfile installs every Debian package that
    provides a shared library graft-server links;
  * the exact command line and environment compose gives the graft service
    (Dockerfile ENTRYPOINT + compose command + environment) start the real
    binary against the real mock model (run with its own compose entrypoint),
    with only the container paths and ports mapped onto this machine; the
    healthcheck route turns 200 and an answer goes through the model;
  * every probe path and port the Kubernetes manifests name is one the server
    serves.
"""
import argparse
import json
import os
import re
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.error
import urllib.request

try:
    import yaml
except ImportError:  # ctest reads 77 as skipped; under CI a skip is a failure
    print("deploy_test: skipped: PyYAML is missing (Debian package python3-yaml)")
    sys.exit(1 if os.environ.get("CI") == "true" else 77)

ARGS = None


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


def apt_packages(instructions):
    packages = []
    for instruction, rest in instructions:
        if instruction != "RUN" or "apt-get install" not in rest:
            continue
        words = shlex.split(rest.split("apt-get install", 1)[1].split("&&")[0])
        packages += [w for w in words if not w.startswith("-")]
    return packages


def exec_form(instructions, wanted):
    found = None
    for instruction, rest in instructions:
        if instruction == wanted:
            found = json.loads(rest)
    return found


def env_of(instructions):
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


def docker_engine_answers():
    if not shutil.which("docker"):
        return False
    return subprocess.run(["docker", "info"], capture_output=True).returncode == 0


class Container(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.stages = dockerfile_stages(os.path.join(ARGS.repo, "docker", "Dockerfile"))
        with open(os.path.join(ARGS.repo, "docker", "compose.yaml")) as f:
            cls.compose = yaml.safe_load(f)

    def test_runtime_packages_cover_what_the_binary_links(self):
        wanted = apt_packages(stage_chain(self.stages, "graft"))
        self.assertIn("libcurl4", wanted)
        closure = subprocess.run(
            ["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests",
             "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances"] + wanted,
            capture_output=True, text=True, check=True).stdout
        provided = set(wanted) | {l.strip().split(":")[-1].strip() for l in closure.splitlines()}
        provided = {p.split(":")[0] for p in provided}
        libraries = re.findall(r"=> (/\S+)", subprocess.run(
            ["ldd", ARGS.server], capture_output=True, text=True, check=True).stdout)
        self.assertGreater(len(libraries), 5)
        missing = []
        for library in libraries:
            owner = subprocess.run(["dpkg", "-S", os.path.realpath(library)],
                                   capture_output=True, text=True)
            if owner.returncode != 0:
                owner = subprocess.run(["dpkg", "-S", library], capture_output=True, text=True)
            self.assertEqual(owner.returncode, 0, f"no Debian package owns {library}")
            package = owner.stdout.split(":")[0]
            if package not in provided:
                missing.append(f"{library} ({package})")
        self.assertEqual(missing, [], "runtime stage lacks packages for these libraries")

    def test_healthchecks_probe_routes_the_servers_serve(self):
        graft_health = [r for i, r in stage_chain(self.stages, "graft") if i == "HEALTHCHECK"]
        self.assertEqual(len(graft_health), 1)
        self.assertIn("/ready", graft_health[0])
        mock_health = [r for i, r in stage_chain(self.stages, "mock-model") if i == "HEALTHCHECK"]
        self.assertIn("/v1/models", mock_health[0])

    def test_compose_publishes_graft_on_loopback_only(self):
        for mapping in self.compose["services"]["graft"]["ports"]:
            self.assertTrue(compose_value(mapping).startswith("127.0.0.1:"), mapping)

    def test_vllm_command_uses_the_current_flag_syntax(self):
        command = [compose_value(c) for c in self.compose["services"]["vllm"]["command"]]
        limit = command[command.index("--limit-mm-per-prompt") + 1]
        self.assertEqual(json.loads(limit), {"image": 8})
        self.assertIn("--enable-auto-tool-choice", command)
        self.assertIn("--tool-call-parser", command)
        self.assertIn("--max-model-len", command)
        self.assertNotIn(":latest", self.compose["services"]["vllm"]["image"])

    @unittest.skipIf(docker_engine_answers(), "a Docker engine answers: ComposeStack runs instead")
    def test_compose_command_line_runs_against_the_mock_model(self):
        graft = self.compose["services"]["graft"]
        graft_stage = stage_chain(self.stages, "graft")
        mock_stage = stage_chain(self.stages, "mock-model")
        mock_port, graft_port = free_port(), free_port()

        # The mock with its own entrypoint; only the port is this machine's.
        mock_argv = exec_form(mock_stage, "ENTRYPOINT")
        mock_argv = [ARGS.mock if a == "mock-model-server" else a for a in mock_argv]
        mock_argv[mock_argv.index("--port") + 1] = str(mock_port)
        scenes = tempfile.mkdtemp(prefix="graft-deploy-scenes-")
        container_paths = {"/etc/graft/graft.json": os.path.join(ARGS.repo, "config", "graft.json"),
                           "/opt/graft/sample": os.path.join(ARGS.repo, "data", "sample"),
                           "/scenes": scenes}
        argv = exec_form(graft_stage, "ENTRYPOINT") + [compose_value(c) for c in graft["command"]]
        argv = [ARGS.server if a == "graft-server" else container_paths.get(a, a) for a in argv]

        env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin")}
        env.update(env_of(graft_stage))
        env.update({k: compose_value(v) for k, v in graft["environment"].items()})
        self.assertEqual(env["GRAFT_MODEL_API_KEY"], "", "compose's default key is empty")
        self.assertIn("--host", argv)  # listening on every interface: keys are required
        self.assertEqual(argv[argv.index("--host") + 1], "0.0.0.0")
        env["GRAFT__SERVER__PORT"] = str(graft_port)
        env["GRAFT__MODEL__BASE_URL"] = env["GRAFT__MODEL__BASE_URL"].replace(
            "http://model:8000", f"http://127.0.0.1:{mock_port}")

        mock = subprocess.Popen(mock_argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        server = subprocess.Popen(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        try:
            wait_for(f"http://127.0.0.1:{mock_port}/v1/models")
            wait_for(f"http://127.0.0.1:{graft_port}/ready")
            question = {"scene_id": "apartment", "backbone": "mllm",
                        "question": "How many chair(s) are in this room?"}
            status, body = http_post_json(f"http://127.0.0.1:{graft_port}/v1/answer", question)
            self.assertEqual(status, 401, body)
            status, body = http_post_json(f"http://127.0.0.1:{graft_port}/v1/answer", question,
                                          key="deploy-test-key-2")
            self.assertEqual(status, 200, body)
            self.assertIn("answer", body)
            requests = json.loads(http_get(f"http://127.0.0.1:{mock_port}/_mock/requests")[1])
            chats = [r for r in requests["requests"] if r.get("path") == "/v1/chat/completions"]
            self.assertEqual(len(chats), 1)
            self.assertNotIn("authorization", {k.lower() for k in chats[0].get("headers", {})})
        finally:
            server.terminate()
            mock.terminate()
            _, err = server.communicate(timeout=10)
            mock.wait(timeout=10)
            shutil.rmtree(scenes)
        self.assertEqual(server.returncode, 0, err.decode(errors="replace"))
        self.assertIn("without an API key", err.decode(errors="replace"))


@unittest.skipUnless(docker_engine_answers(), "no Docker engine answers `docker info`")
class ComposeStack(unittest.TestCase):
    def test_cpu_profile_answers(self):
        compose = ["docker", "compose", "-f", os.path.join(ARGS.repo, "docker", "compose.yaml"),
                   "--profile", "cpu"]
        port = free_port()
        env = dict(os.environ, GRAFT_PORT=str(port), **GIVEN)
        subprocess.run(compose + ["up", "-d", "--build", "--wait"], env=env, check=True)
        try:
            wait_for(f"http://127.0.0.1:{port}/ready", seconds=120)
            status, body = http_post_json(f"http://127.0.0.1:{port}/v1/answer", {
                "scene_id": "apartment", "backbone": "mllm",
                "question": "How many chair(s) are in this room?"}, key="deploy-test-key-1")
            self.assertEqual(status, 200, body)
        finally:
            subprocess.run(compose + ["down"], env=env)


class Kubernetes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        folder = os.path.join(ARGS.repo, "deploy", "k8s")
        cls.documents = []
        for name in sorted(os.listdir(folder)):
            if name.endswith(".yaml"):
                with open(os.path.join(folder, name)) as f:
                    cls.documents += [d for d in yaml.safe_load_all(f) if d]
        cls.kinds = {d["kind"]: d for d in cls.documents}

    def test_every_kind_is_there(self):
        for kind in ["Deployment", "Service", "ConfigMap", "HorizontalPodAutoscaler",
                     "PersistentVolumeClaim"]:
            self.assertIn(kind, self.kinds)

    def test_probes_and_ports_are_served(self):
        container = self.kinds["Deployment"]["spec"]["template"]["spec"]["containers"][0]
        ports = {p["name"]: p["containerPort"] for p in container["ports"]}
        env = {e["name"]: e.get("value") for e in container["env"]}
        self.assertEqual(str(ports["http"]), env["GRAFT__SERVER__PORT"])
        service_port = self.kinds["Service"]["spec"]["ports"][0]
        self.assertIn(service_port["targetPort"], ports)

        probes = {k: container[k]["httpGet"] for k in
                  ["readinessProbe", "livenessProbe", "startupProbe"]}
        self.assertEqual(probes["readinessProbe"]["path"], "/ready")
        # The inbound keys come from a Secret that must exist: the image listens
        # on 0.0.0.0, where the server refuses to start without keys.
        keys = [e for e in container["env"] if e["name"] == "GRAFT_API_KEYS"]
        self.assertEqual(len(keys), 1)
        self.assertFalse(keys[0]["valueFrom"]["secretKeyRef"].get("optional", False))
        settings = {k: v for k, v in self.kinds["ConfigMap"]["data"].items()}
        port = free_port()
        env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), **settings,
               "GRAFT__SERVER__PORT": str(port), "GRAFT_API_KEYS": "k8s-test-key"}
        # The image's entrypoint host; the kubelet probes with the pod's address as Host.
        server = subprocess.Popen([ARGS.server, "--host", "0.0.0.0",
                                   "--scenes", os.path.join(ARGS.repo, "data", "sample")],
                                  env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            wait_for(f"http://127.0.0.1:{port}/ready")
            for name, probe in probes.items():
                self.assertIn(probe["port"], ports, name)
                # Probes send no key.
                self.assertEqual(http_get(f"http://127.0.0.1:{port}{probe['path']}")[0], 200, name)
            self.assertEqual(http_get(f"http://127.0.0.1:{port}/v1/scenes")[0], 401)
        finally:
            server.terminate()
            server.wait(timeout=10)
        self.assertEqual(server.returncode, 0)

    def test_hpa_targets_the_deployment(self):
        target = self.kinds["HorizontalPodAutoscaler"]["spec"]["scaleTargetRef"]
        self.assertEqual(target["name"], self.kinds["Deployment"]["metadata"]["name"])


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True)
    parser.add_argument("--server", required=True)
    parser.add_argument("--mock", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
