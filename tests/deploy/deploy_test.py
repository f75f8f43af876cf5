#!/usr/bin/env python3
"""Checks the container and Kubernetes set-up against the real binaries,
without an engine or a cluster (scripts/container-test.sh builds and runs the
image and renders the manifests: tests/deploy/container_test.py):
  * the runtime stage of docker/Dockerfile installs every Debian package that
    provides a shared library graft-server links;
  * the exact command line and environment compose gives the graft service
    (Dockerfile ENTRYPOINT + compose command + environment) start the real
    binary against the real mock model (run with its own compose entrypoint),
    with only the container paths and ports mapped onto this machine; the
    healthcheck route turns 200 and an answer goes through the model;
  * both compose services carry the image's healthchecks (compose 1.29 reads
    health only from the file) and wait out the server's drain on stop;
  * every probe path and port the Kubernetes manifests name is one the server
    serves.
"""
import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import unittest

try:
    import yaml
except ImportError:  # ctest reads 77 as skipped; under CI a skip is a failure
    print("deploy_test: skipped: PyYAML is missing (Debian package python3-yaml)")
    sys.exit(1 if os.environ.get("CI") == "true" else 77)

from deploy_support import (DRAIN_MARGIN_S, compose_value, dockerfile_stages, drain_s,
                            duration_s, env_of, free_port, http_get, http_post_json, stage_chain, wait_for)

ARGS = None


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
        for stage, service, path in [("graft", "graft-cpu", "/ready"), ("graft", "graft", "/ready"),
                                     ("mock-model", "mock-model", "/v1/models")]:
            image_checks = [r for i, r in stage_chain(self.stages, stage) if i == "HEALTHCHECK"]
            self.assertEqual(len(image_checks), 1, stage)
            self.assertIn(path, image_checks[0])
            test = self.compose["services"][service]["healthcheck"]["test"]
            self.assertEqual(test[:3], ["CMD", "curl", "-fsS"], service)
            self.assertTrue(test[3].startswith("http://127.0.0.1:") and test[3].endswith(path), test)

    def test_compose_waits_for_the_model_in_the_same_profile(self):
        services = self.compose["services"]
        for graft, model in [("graft", "vllm"), ("graft-cpu", "mock-model")]:
            self.assertEqual(services[graft]["profiles"], services[model]["profiles"])
            self.assertEqual(services[graft]["depends_on"],
                             {model: {"condition": "service_healthy"}})
            self.assertIn("model", services[model]["networks"]["default"]["aliases"])
            self.assertIn("healthcheck", services[model])

    def test_compose_stop_waits_out_the_drain(self):
        effective = json.loads(subprocess.run(
            [ARGS.server, "--config", os.path.join(ARGS.repo, "config", "graft.json"), "--print-config"],
            capture_output=True, text=True, check=True).stdout)
        for name in ["graft", "graft-cpu"]:
            grace = duration_s(self.compose["services"][name]["stop_grace_period"])
            self.assertGreaterEqual(grace, drain_s(effective) + DRAIN_MARGIN_S, name)

    def test_compose_publishes_graft_on_loopback_only(self):
        for name in ["graft", "graft-cpu"]:
            for mapping in self.compose["services"][name]["ports"]:
                self.assertTrue(compose_value(mapping).startswith("127.0.0.1:"), mapping)

    def test_vllm_command_uses_the_current_flag_syntax(self):
        command = [compose_value(c) for c in self.compose["services"]["vllm"]["command"]]
        limit = command[command.index("--limit-mm-per-prompt") + 1]
        self.assertEqual(json.loads(limit), {"image": 8})
        self.assertIn("--enable-auto-tool-choice", command)
        self.assertIn("--tool-call-parser", command)
        self.assertIn("--max-model-len", command)
        self.assertNotIn(":latest", self.compose["services"]["vllm"]["image"])

    def test_compose_command_line_runs_against_the_mock_model(self):
        graft = self.compose["services"]["graft-cpu"]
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
                           "/scenes": scenes,
                           "/var/lib/graft/scenes": os.path.join(scenes, "live")}
        argv = exec_form(graft_stage, "ENTRYPOINT") + [compose_value(c) for c in graft["command"]]
        argv = [ARGS.server if a == "graft-server" else container_paths.get(a, a) for a in argv]

        env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin")}
        env.update({k: container_paths.get(v, v) for k, v in env_of(graft_stage).items()})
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


class Kubernetes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        folder = os.path.join(ARGS.repo, "deploy", "k8s", "base")
        with open(os.path.join(folder, "kustomization.yaml")) as f:
            resources = yaml.safe_load(f)["resources"]
        cls.documents = []
        for name in resources:
            with open(os.path.join(folder, name)) as f:
                cls.documents += [d for d in yaml.safe_load_all(f) if d]
        cls.kinds = {d["kind"]: d for d in cls.documents}

    def test_every_kind_is_there(self):
        for kind in ["Deployment", "Service", "ConfigMap", "HorizontalPodAutoscaler",
                     "PersistentVolumeClaim", "PodDisruptionBudget"]:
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
