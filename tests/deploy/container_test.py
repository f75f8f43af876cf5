#!/usr/bin/env python3
"""Runs the deployment files (scripts/container-test.sh sets the stage):

Kubernetes: renders deploy/k8s (and its queue-autoscaling variant) with
`kubectl kustomize` and checks, on the rendered objects, what the kubelet and
the API server enforce and a reading misses: a numeric non-root user that is
the image's, every Secret and ConfigMap key a pod reads exists, is optional
or is one the docs tell the operator to create, probes on served paths and
declared ports, a grace period over the server's drain and a memory limit
over its upload limit (both from the server's effective settings,
`graft-server --print-config` with the ConfigMap's variables).

ComposeStack: runs docker/compose.yaml's cpu profile from the images the
script built, then asks GraFT through the published port (ready, a tool call,
a BEV PNG, 401 without a key, an mllm answer that the mock model container
recorded, a scene upload into the live-scenes volume), checks the processes'
numeric uid and both healthchecks, stops GraFT with answers in flight and
checks they complete, and takes the stack down.
"""
import argparse
import concurrent.futures
import glob
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.request

import yaml

from deploy_support import (DRAIN_MARGIN_S, dockerfile_stages, drain_s, env_of, free_port,
                            http_get, http_post_json, stage_chain, wait_for)

ARGS = None
API_KEY = "container-test-key"
ADMIN_KEY = "container-test-admin"
UPLOAD_HEADROOM = 512 * 2**20  # beside one upload held in memory


def image_user(repo):
    """(uid, gid) of the graft stage's USER, which must be numeric."""
    stages = dockerfile_stages(os.path.join(repo, "docker", "Dockerfile"))
    users = [rest for instruction, rest in stage_chain(stages, "graft") if instruction == "USER"]
    uid, _, gid = users[-1].partition(":")
    return int(uid), int(gid or uid)


def quantity_bytes(text):
    """A Kubernetes memory quantity ("1536Mi", "2G", "1073741824") in bytes."""
    units = {"": 1, "k": 10**3, "M": 10**6, "G": 10**9, "T": 10**12,
             "Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "Ti": 2**40}
    m = re.fullmatch(r"(\d+)([kMGT]i?|Ki)?", str(text))
    if not m:
        raise ValueError(f"not a memory quantity: {text!r}")
    return int(m.group(1)) * units[m.group(2) or ""]


def kustomize(folder):
    rendered = subprocess.run(["kubectl", "kustomize", folder], capture_output=True, text=True,
                              check=True).stdout
    return [d for d in yaml.safe_load_all(rendered) if d]


def one(documents, kind):
    found = [d for d in documents if d["kind"] == kind]
    assert len(found) == 1, f"{len(found)} {kind} objects rendered"
    return found[0]


def documented_secrets(repo):
    """Secret name -> keys, from the `kubectl create secret generic` commands the
    README, the docs and the manifests' comments give the operator."""
    paths = [os.path.join(repo, "README.md")]
    paths += sorted(glob.glob(os.path.join(repo, "docs", "*.md")))
    for folder, _, names in os.walk(os.path.join(repo, "deploy", "k8s")):
        paths += [os.path.join(folder, n) for n in names if n.endswith(".yaml")]
    texts = []
    for path in paths:
        with open(path) as f:
            texts.append(f.read())
    secrets = {}
    for text in texts:
        for command in re.findall(r"kubectl create secret generic [^`\n]*(?:\n[^`\n#]*--from[^`\n]*)*",
                                  text):
            words = command.split()
            keys = {w.split("=", 2)[1] for w in words if w.startswith("--from-literal=")}
            secrets.setdefault(words[4], set()).update(keys)
    return secrets


class Kubernetes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        k8s = os.path.join(ARGS.repo, "deploy", "k8s")
        cls.documents = kustomize(k8s)
        cls.queue_documents = kustomize(os.path.join(k8s, "queue-autoscaling"))
        cls.deployment = one(cls.documents, "Deployment")
        cls.pod = cls.deployment["spec"]["template"]["spec"]
        cls.container = cls.pod["containers"][0]
        cls.configmaps = {d["metadata"]["name"]: d for d in cls.documents if d["kind"] == "ConfigMap"}
        # What the container sees: the image's ENV, then the pod's.
        settings = env_of(stage_chain(dockerfile_stages(os.path.join(ARGS.repo, "docker", "Dockerfile")),
                                      "graft"))
        for source in cls.container.get("envFrom", []):
            settings.update(cls.configmaps[source["configMapRef"]["name"]]["data"])
        settings.update({e["name"]: e["value"] for e in cls.container["env"] if "value" in e})
        cls.settings = settings
        cls.effective = json.loads(subprocess.run(
            [ARGS.server, "--config", os.path.join(ARGS.repo, "config", "graft.json"), "--print-config"],
            env={"PATH": os.environ.get("PATH", "/usr/bin:/bin"), **settings},
            capture_output=True, text=True, check=True).stdout)

    def test_user_is_the_images_numeric_non_root_user(self):
        uid, gid = image_user(ARGS.repo)
        self.assertNotEqual(uid, 0)
        security = self.pod["securityContext"]
        self.assertTrue(security["runAsNonRoot"])
        self.assertEqual((security["runAsUser"], security["runAsGroup"]), (uid, gid))
        self.assertEqual(security["fsGroup"], gid)
        container = self.container["securityContext"]
        self.assertTrue(container["readOnlyRootFilesystem"])
        self.assertFalse(container["allowPrivilegeEscalation"])
        self.assertEqual(container["capabilities"]["drop"], ["ALL"])

    def test_the_writable_paths_are_volumes(self):
        mounts = {m["mountPath"]: m for m in self.container["volumeMounts"]}
        self.assertIn(self.effective["live"]["data_dir"], mounts)
        self.assertFalse(mounts[self.effective["live"]["data_dir"]].get("readOnly", False))
        volumes = {v["name"]: v for v in self.pod["volumes"]}
        for mount in mounts.values():
            self.assertIn(mount["name"], volumes)
        live = volumes[mounts[self.effective["live"]["data_dir"]]["name"]]
        self.assertGreaterEqual(quantity_bytes(live["emptyDir"]["sizeLimit"]),
                                self.effective["live"]["max_scene_bytes"])

    def test_every_key_a_pod_reads_exists_or_is_optional(self):
        documented = documented_secrets(ARGS.repo)
        secrets = {d["metadata"]["name"]: d for d in self.documents if d["kind"] == "Secret"}
        for entry in self.container["env"]:
            ref = entry.get("valueFrom", {})
            for kind, objects in [("secretKeyRef", secrets), ("configMapKeyRef", self.configmaps)]:
                if kind not in ref or ref[kind].get("optional", False):
                    continue
                name, key = ref[kind]["name"], ref[kind]["key"]
                if name in objects:
                    self.assertIn(key, {**objects[name].get("data", {}),
                                        **objects[name].get("stringData", {})}, entry["name"])
                else:
                    self.assertEqual(kind, "secretKeyRef", f"ConfigMap {name} is not rendered")
                    self.assertIn(key, documented.get(name, set()),
                                  f"{entry['name']}: Secret {name} key {key} is neither rendered, "
                                  "optional, nor in a documented `kubectl create secret` command")
        for source in self.container.get("envFrom", []):
            if "configMapRef" in source and not source["configMapRef"].get("optional", False):
                self.assertIn(source["configMapRef"]["name"], self.configmaps)

    def test_probes_name_served_paths_and_declared_ports(self):
        with open(os.path.join(ARGS.repo, "openapi", "openapi.yaml")) as f:
            paths = yaml.safe_load(f)["paths"]
        ports = {p["name"]: p["containerPort"] for p in self.container["ports"]}
        self.assertEqual(ports["http"], self.effective["server"]["port"])
        for name in ["readinessProbe", "livenessProbe", "startupProbe"]:
            probe = self.container[name]["httpGet"]
            self.assertIn(probe["port"], ports, name)
            self.assertIn("get", paths[probe["path"]], name)
            self.assertEqual(paths[probe["path"]]["get"].get("security"), [], f"{name} needs no key")
        self.assertEqual(self.container["readinessProbe"]["httpGet"]["path"], "/ready")
        service = one(self.documents, "Service")
        for port in service["spec"]["ports"]:
            self.assertIn(port["targetPort"], ports)
        labels = self.deployment["spec"]["template"]["metadata"]["labels"]
        self.assertLessEqual(service["spec"]["selector"].items(), labels.items())

    def test_grace_period_covers_the_drain(self):
        pre_stop = self.container["lifecycle"]["preStop"]["exec"]["command"]
        self.assertEqual(pre_stop[0], "sleep")
        needed = int(pre_stop[1]) + drain_s(self.effective) + DRAIN_MARGIN_S
        self.assertGreaterEqual(self.pod["terminationGracePeriodSeconds"], needed)

    def test_memory_limit_holds_an_upload(self):
        limit = quantity_bytes(self.container["resources"]["limits"]["memory"])
        self.assertGreaterEqual(limit, self.effective["server"]["admin_body_limit_bytes"] + UPLOAD_HEADROOM)
        request = quantity_bytes(self.container["resources"]["requests"]["memory"])
        self.assertLessEqual(request, limit)

    def test_the_autoscaler_owns_the_replica_count(self):
        hpa = one(self.documents, "HorizontalPodAutoscaler")
        self.assertEqual(hpa["spec"]["scaleTargetRef"]["name"], self.deployment["metadata"]["name"])
        self.assertNotIn("replicas", self.deployment["spec"])
        self.assertEqual([m["resource"]["name"] for m in hpa["spec"]["metrics"]], ["cpu"])
        self.assertIn("cpu", self.container["resources"]["requests"])  # utilization needs it
        pdb = one(self.documents, "PodDisruptionBudget")
        labels = self.deployment["spec"]["template"]["metadata"]["labels"]
        self.assertLessEqual(pdb["spec"]["selector"]["matchLabels"].items(), labels.items())
        self.assertLess(pdb["spec"]["minAvailable"], hpa["spec"]["minReplicas"])

    def test_the_image_is_the_one_compose_builds(self):
        with open(os.path.join(ARGS.repo, "docker", "compose.yaml")) as f:
            compose = yaml.safe_load(f)
        default = re.fullmatch(r"\$\{GRAFT_IMAGE:-([^}]+)\}", compose["services"]["graft"]["image"])
        self.assertEqual(self.container["image"], default.group(1))

    def test_queue_variant_scales_on_a_metric_the_server_exports(self):
        hpa = one(self.queue_documents, "HorizontalPodAutoscaler")
        pods = [m["pods"] for m in hpa["spec"]["metrics"] if m["type"] == "Pods"]
        self.assertEqual(len(pods), 1)
        metric = pods[0]["metric"]["name"]
        with open(os.path.join(ARGS.repo, "deploy", "k8s", "queue-autoscaling",
                               "prometheus-adapter-rules.yaml")) as f:
            rules = yaml.safe_load(f)["rules"]
        self.assertIn(metric, [r["name"]["as"] for r in rules])
        self.assertTrue(any(r["seriesQuery"].startswith(metric + "{") for r in rules))
        template = one(self.queue_documents, "Deployment")["spec"]["template"]
        annotations = template["metadata"]["annotations"]
        self.assertEqual(int(annotations["prometheus.io/port"]), self.effective["server"]["port"])

        port = free_port()
        env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), **self.settings,
               "GRAFT__SERVER__PORT": str(port), "GRAFT_API_KEYS": API_KEY}
        live = tempfile.mkdtemp(prefix="graft-k8s-live-")
        env["GRAFT__LIVE__DATA_DIR"] = live
        server = subprocess.Popen([ARGS.server, "--host", "127.0.0.1",
                                   "--scenes", os.path.join(ARGS.repo, "data", "sample")],
                                  env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            wait_for(f"http://127.0.0.1:{port}/ready")
            request = urllib.request.Request(f"http://127.0.0.1:{port}{annotations['prometheus.io/path']}",
                                             headers={"Authorization": "Bearer " + API_KEY})
            with urllib.request.urlopen(request, timeout=5) as r:
                text = r.read().decode()
            self.assertRegex(text, rf"(?m)^# TYPE {metric} gauge$")
            self.assertRegex(text, rf"(?m)^{metric} \d+$")
        finally:
            server.terminate()
            server.wait(timeout=10)
            os.rmdir(live)


def docker(*argv, check=True):
    """What a docker command prints, its stderr after its stdout (`docker logs`
    replays a container's stderr there)."""
    done = subprocess.run(["docker", *argv], capture_output=True, text=True, check=check)
    return (done.stdout + done.stderr).strip() if argv[0] == "logs" else done.stdout.strip()


class Stack(unittest.TestCase):
    """A compose project run from the images built here (cls.compose, cls.env)."""

    @classmethod
    def define(cls, project, compose_files, profiles):
        """The project's port, scenes folder, environment and compose command."""
        cls.port = free_port()
        cls.scenes = tempfile.mkdtemp(prefix=f"{project}-scenes-")
        os.chmod(cls.scenes, 0o755)
        cls.env = dict(os.environ, GRAFT_PORT=str(cls.port), GRAFT_API_KEYS=API_KEY,
                       GRAFT_ADMIN_KEYS=ADMIN_KEY, GRAFT_SCENES_DIR=cls.scenes,
                       GRAFT_IMAGE=ARGS.graft_image, GRAFT_MOCK_IMAGE=ARGS.mock_image,
                       GRAFT_MODEL="mock-model")
        cls.compose = shlex.split(ARGS.compose) + ["-p", f"{project}-{os.getpid()}"]
        for name in compose_files:
            cls.compose += ["-f", os.path.join(ARGS.repo, "docker", name)]
        for name in profiles:
            cls.compose += ["--profile", name]
        cls.base = f"http://127.0.0.1:{cls.port}"

    @classmethod
    def take_down(cls):
        subprocess.run(cls.compose + ["down", "-v", "-t", "5"], env=cls.env, capture_output=True)
        os.rmdir(cls.scenes)

    @classmethod
    def compose_run(cls, *argv):
        done = subprocess.run(cls.compose + list(argv), env=cls.env, capture_output=True, text=True)
        if done.returncode != 0:
            raise AssertionError(f"compose {' '.join(argv)} failed:\n{done.stderr}")
        return done.stdout

    @staticmethod
    def wait_healthy(container, seconds=120):
        deadline = time.time() + seconds
        status = ""
        while time.time() < deadline:
            status = docker("inspect", "-f", "{{.State.Health.Status}}", container)
            if status in ("healthy", "unhealthy"):
                break
            time.sleep(0.5)
        return status


class ComposeStack(Stack):
    """One stack for every test here; the last test stops GraFT."""

    @classmethod
    def setUpClass(cls):
        cls.define("graft-container-test", ["compose.yaml"], ["cpu"])
        cls.compose_run("up", "-d", "--no-build")
        try:
            cls.graft = cls.compose_run("ps", "-q", "graft-cpu").strip()
            cls.mock = cls.compose_run("ps", "-q", "mock-model").strip()
            cls.health = {name: cls.wait_healthy(container)
                          for name, container in [("graft-cpu", cls.graft), ("mock-model", cls.mock)]}
        except BaseException:
            cls.tearDownClass()
            raise

    @classmethod
    def tearDownClass(cls):
        if cls.__dict__.get("graft"):
            print(docker("logs", "--tail", "20", cls.graft, check=False), file=sys.stderr)
        cls.take_down()

    def mock_get(self, path):
        return json.loads(docker("exec", self.mock, "curl", "-fsS", f"http://127.0.0.1:8000{path}"))

    def mock_post(self, path, body):
        return json.loads(docker("exec", self.mock, "curl", "-fsS", "-H", "Content-Type: application/json",
                                 "-d", json.dumps(body), f"http://127.0.0.1:8000{path}"))

    def chats(self):
        return [r for r in self.mock_get("/_mock/requests")["requests"]
                if r.get("path") == "/v1/chat/completions"]

    def test_a_both_healthchecks_turn_healthy(self):
        self.assertEqual(self.health, {"graft-cpu": "healthy", "mock-model": "healthy"})

    def test_a_processes_run_as_the_images_numeric_user(self):
        uid, gid = image_user(ARGS.repo)
        self.assertEqual(docker("image", "inspect", "-f", "{{.Config.User}}", ARGS.graft_image), f"{uid}:{gid}")
        for container in [self.graft, self.mock]:
            status = docker("exec", container, "cat", "/proc/1/status")
            uids = re.search(r"(?m)^Uid:\s+(.*)$", status).group(1).split()
            gids = re.search(r"(?m)^Gid:\s+(.*)$", status).group(1).split()
            self.assertEqual(set(uids), {str(uid)}, container)
            self.assertEqual(set(gids), {str(gid)}, container)
            self.assertEqual(docker("inspect", "-f", "{{.HostConfig.ReadonlyRootfs}}", container), "true")

    def test_b_ready_and_the_probe_paths_answer_without_a_key(self):
        with open(os.path.join(ARGS.repo, "deploy", "k8s", "base", "deployment.yaml")) as f:
            container = yaml.safe_load(f)["spec"]["template"]["spec"]["containers"][0]
        for name in ["readinessProbe", "livenessProbe", "startupProbe"]:
            self.assertEqual(http_get(self.base + container[name]["httpGet"]["path"])[0], 200, name)

    def test_b_a_tool_call_needs_the_key(self):
        with open(os.path.join(ARGS.repo, "data", "sample", "apartment", "scene.json")) as f:
            scene = json.load(f)
        chairs = sorted(o["id"] for o in scene["objects"] if o["class"] == "chair")
        self.assertGreater(len(chairs), 0)
        url = self.base + "/v1/scenes/apartment/tools/count"
        status, body = http_post_json(url, {"class": "chair"})
        self.assertEqual(status, 401, body)
        self.assertEqual(body["error"]["code"], 401)
        status, body = http_post_json(url, {"class": "chair"}, key=API_KEY)
        self.assertEqual(status, 200, body)
        [counted] = body["result"]["classes"]
        self.assertEqual((counted["count"], sorted(counted["instance_ids"])), (len(chairs), chairs))

    def test_b_a_bev_png_comes_back(self):
        body = json.dumps({"standing": "bed", "facing": "wardrobe", "target": "desk"}).encode()
        request = urllib.request.Request(
            self.base + "/v1/scenes/apartment/bev/relative-direction", data=body,
            headers={"Content-Type": "application/json", "Accept": "image/png",
                     "Authorization": "Bearer " + API_KEY})
        with urllib.request.urlopen(request, timeout=30) as r:
            self.assertEqual(r.status, 200)
            self.assertEqual(r.headers["Content-Type"], "image/png")
            png = r.read()
        self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
        self.assertGreater(len(png), 1000)

    def test_c_an_mllm_answer_goes_through_the_mock_container(self):
        before = len(self.chats())
        status, body = http_post_json(self.base + "/v1/answer", {
            "scene_id": "apartment", "backbone": "mllm",
            "question": "How many chair(s) are in this room?"}, key=API_KEY)
        self.assertEqual(status, 200, body)
        self.assertIn("answer", body)
        chats = self.chats()
        self.assertGreater(len(chats), before)
        self.assertEqual(chats[-1]["body"]["model"], "mock-model")

    def test_c_an_upload_lands_in_the_live_volume(self):
        with open(os.path.join(ARGS.repo, "data", "sample", "apartment", "scene.json"), "rb") as f:
            scene = f.read()
        request = urllib.request.Request(
            self.base + "/v1/scenes/uploaded", data=scene, method="PUT",
            headers={"Content-Type": "application/json", "Authorization": "Bearer " + ADMIN_KEY})
        with urllib.request.urlopen(request, timeout=30) as r:
            self.assertEqual(r.status, 201)
        files = docker("exec", self.graft, "find", "/var/lib/graft/scenes", "-name", "uploaded.json")
        self.assertTrue(files.endswith("/uploaded.json"), files)

    def test_z_sigterm_lets_answers_in_flight_finish(self):
        in_flight = 3
        self.mock_post("/_mock/reset", {})
        reply = "There are 4 chairs (scripted, delayed)."
        # Long enough for compose to start up and send the signal mid-call.
        self.mock_post("/_mock/script", [{"fault": "delay", "ms": 10000, "text": reply}] * in_flight)
        question = {"scene_id": "apartment", "backbone": "mllm",
                    "question": "How many chair(s) are in this room?"}
        with concurrent.futures.ThreadPoolExecutor(in_flight) as pool:
            answers = [pool.submit(http_post_json, self.base + "/v1/answer", question, 60, API_KEY)
                       for _ in range(in_flight)]
            deadline = time.time() + 30
            while len(self.chats()) < in_flight and time.time() < deadline:
                time.sleep(0.1)
            self.assertEqual(len(self.chats()), in_flight, "the answers did not reach the model")
            # What `compose stop` and a kubelet do: SIGTERM, then wait out the grace period.
            self.compose_run("stop", "graft-cpu")
            for answer in answers:
                status, body = answer.result()
                self.assertEqual(status, 200, body)
                self.assertEqual(body["answer_text"], reply)
        state = json.loads(docker("inspect", "-f", "{{json .State}}", self.graft))
        self.assertFalse(state["Running"])
        self.assertEqual(state["ExitCode"], 0)
        # The server's stderr, in order: the signal came before the answers were sent.
        log = docker("logs", self.graft).splitlines()
        signal = [i for i, line in enumerate(log) if "SIGTERM received" in line]
        answered = [i for i, line in enumerate(log) if "POST /v1/answer 200" in line][-in_flight:]
        self.assertEqual(len(signal), 1, log)
        self.assertLess(signal[0], min(answered), "SIGTERM came after the answers: none was in flight")


class SharedStoreStack(Stack):
    """docker/compose.redis.yaml over the cpu stack: a scene PUT through GraFT is
    committed to the Redis container, and a restarted GraFT serves it again
    from there (what the shared store promises: restarts lose nothing)."""

    @classmethod
    def setUpClass(cls):
        cls.define("graft-container-redis", ["compose.yaml", "compose.redis.yaml"], ["cpu", "redis"])
        cls.compose_run("build", "redis")
        cls.compose_run("up", "-d", "--no-build")
        try:
            cls.graft = cls.compose_run("ps", "-q", "graft-cpu").strip()
            cls.redis = cls.compose_run("ps", "-q", "redis").strip()
            cls.health = cls.wait_healthy(cls.graft)
        except BaseException:
            cls.tearDownClass()
            raise

    @classmethod
    def tearDownClass(cls):
        cls.take_down()

    def scene_versions(self):
        request = urllib.request.Request(self.base + "/v1/scenes", headers={"Authorization": "Bearer " + API_KEY})
        with urllib.request.urlopen(request, timeout=30) as r:
            return {s["id"]: s["version"] for s in json.load(r)["scenes"]}

    def test_a_put_is_stored_in_redis_and_survives_a_restart_of_graft(self):
        self.assertEqual(self.health, "healthy")
        with open(os.path.join(ARGS.repo, "data", "sample", "apartment", "scene.json"), "rb") as f:
            scene = f.read()
        request = urllib.request.Request(
            self.base + "/v1/scenes/kitchen", data=scene, method="PUT",
            headers={"Content-Type": "application/json", "Authorization": "Bearer " + ADMIN_KEY})
        with urllib.request.urlopen(request, timeout=30) as r:
            self.assertEqual(r.status, 201)
            version = json.load(r)["scene_version"]
        keys = docker("exec", self.redis, "redis-cli", "--scan", "--pattern", "graft:*").split()
        self.assertIn("graft:scene:kitchen", keys)
        self.compose_run("restart", "graft-cpu")
        self.assertEqual(self.wait_healthy(self.graft), "healthy")
        self.assertEqual(self.scene_versions().get("kitchen"), version)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True)
    parser.add_argument("--server", help="graft-server built here: its effective settings (Kubernetes)")
    parser.add_argument("--compose", default="docker compose", help="the compose command (ComposeStack)")
    parser.add_argument("--graft-image")
    parser.add_argument("--mock-image")
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
