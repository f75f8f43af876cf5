"""graft_client against the real graft-server binary on a loopback port (the bundled sample
apartment); test_transport.py covers retries and connections against stub servers, and
test_install.py the offline installs.

Run by ctest with GRAFT_SERVER_BINARY, GRAFT_CONFIG_FILE and GRAFT_SAMPLE_DIR set; by hand:
    GRAFT_SERVER_BINARY=build/server/graft-server GRAFT_CONFIG_FILE=config/graft.json \\
    GRAFT_SAMPLE_DIR=data/sample PYTHONPATH=clients/python python3 -m unittest discover clients/python/tests
"""

import json
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.request
from pathlib import Path

from graft_client import (AuthenticationError, BadRequestError, BevView, ConflictError, GraftClient, GraftError,
                          NotFoundError, PreconditionFailedError, RateLimitError)

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _required_env(name: str) -> str:
    value = os.environ.get(name)
    if not value:
        raise unittest.SkipTest(f"{name} is not set (ctest sets it)")
    return value


class ServerFixture(unittest.TestCase):
    """Starts graft-server on the sample apartment for the test class."""

    server: subprocess.Popen
    graft: GraftClient
    extra_args: list = []
    extra_env: dict = {}

    @classmethod
    def setUpClass(cls) -> None:
        binary = _required_env("GRAFT_SERVER_BINARY")
        config = _required_env("GRAFT_CONFIG_FILE")
        sample = Path(_required_env("GRAFT_SAMPLE_DIR")) / "apartment" / "scene.json"
        cls.log = tempfile.TemporaryFile()
        cls.server = subprocess.Popen([binary, "--config", config, "--scenes", str(sample), "--port", "0",
                                       *cls.extra_args],
                                      stdout=subprocess.PIPE, stderr=cls.log, env={**os.environ, **cls.extra_env})
        line = cls.server.stdout.readline().decode()  # "graft-server listening on http://HOST:PORT"
        if "listening on http://" not in line:
            cls.server.kill()
            raise RuntimeError(f"graft-server did not start: {line!r}")
        port = int(line.rsplit(":", 1)[1])
        cls.graft = GraftClient(f"http://127.0.0.1:{port}", timeout_s=30)
        cls.graft.ready()  # retried while the scene loads

    @classmethod
    def tearDownClass(cls) -> None:
        cls.graft.close()
        cls.server.terminate()
        cls.server.wait(timeout=10)
        cls.server.stdout.close()
        cls.log.close()


class RealServer(ServerFixture):
    def test_service_routes(self) -> None:
        self.assertEqual(self.graft.health()["status"], "ok")
        self.assertEqual(self.graft.ready()["scenes"], 1)
        names = [t["function"]["name"] for t in self.graft.tools()]
        self.assertEqual(names, ["count", "size", "distance", "proximity", "room"])

    def test_scene_routes(self) -> None:
        listed = self.graft.scenes()
        self.assertIn("apartment", json.dumps(listed))
        scene = self.graft.scene("apartment")
        self.assertEqual(scene["id"], "apartment")
        self.assertGreater(scene["objects"], 10)
        graph = self.graft.scene_graph("apartment")
        self.assertGreater(len(json.dumps(graph)), 1000)

    def test_symbolic_tools(self) -> None:
        count = self.graft.count("apartment", "chair")["result"]
        self.assertGreater(count["classes"][0]["count"], 1)
        size = self.graft.size("apartment", "sofa")["result"]
        self.assertGreater(size["longest"], 1.0)
        distance = self.graft.distance("apartment", "sofa", "tv")["result"]
        self.assertGreater(distance["distance"], 0.0)
        proximity = self.graft.proximity("apartment", "sofa", ["tv", "bed"])["result"]
        self.assertIn(proximity["nearest"], ("tv", "bed"))
        rooms = self.graft.room("apartment")["result"]
        self.assertGreater(rooms["total_floor_area"], 10.0)
        self.assertEqual(self.graft.tool("apartment", "count", {"class": "chair"})["result"], count)

    def test_bev_views_are_png_bytes_with_their_reply(self) -> None:
        view = self.graft.bev_relative_direction("apartment", standing="sofa", facing="tv", target="stove")
        self.assertIsInstance(view, BevView)
        self.assertTrue(view.png.startswith(PNG_SIGNATURE))
        self.assertIn("key", json.dumps(view.reply))
        route = self.graft.bev_route("apartment", start="sofa", facing="tv", target="refrigerator")
        self.assertTrue(route.png.startswith(PNG_SIGNATURE))

    def test_frames_ranking_and_appearance(self) -> None:
        page = self.graft.frames("apartment", offset=0, limit=5)
        self.assertEqual(len(page["frames"]), 5)
        image = self.graft.frame_image("apartment", page["frames"][0]["index"])
        self.assertGreater(len(image.data), 100)
        self.assertTrue(image.content_type.startswith("image/"))
        ranking = self.graft.rank_frames("apartment", classes=["sofa"], k=2)
        self.assertEqual(len(ranking["frames"]), 2)
        order = self.graft.appearance_order("apartment", ["sofa", "bed"])
        self.assertEqual(len(order["classes"]), 2)

    def test_answer(self) -> None:
        reply = self.graft.answer("apartment", "How many chair(s) are in this room?")
        self.assertFalse(reply["needs_model"])
        self.assertEqual(reply["module"], "tools")

    def test_errors_are_classes_carrying_the_error_shape_and_request_id(self) -> None:
        with self.assertRaises(NotFoundError) as missing:
            self.graft.count("no-such-scene", "chair")
        self.assertEqual(missing.exception.status, 404)
        self.assertEqual(missing.exception.type, "not_found_error")
        self.assertRegex(missing.exception.request_id, r"^[0-9a-f]{32}$")
        self.assertIn(missing.exception.request_id, str(missing.exception))
        with self.assertRaises(BadRequestError) as bad:
            self.graft.tool("apartment", "count", {"class": 7})
        self.assertIsInstance(bad.exception, GraftError)
        self.assertEqual(bad.exception.status, 400)
        self.assertEqual(bad.exception.type, "invalid_request_error")
        self.assertEqual(bad.exception.details.get("field"), "/class")
        self.assertTrue(bad.exception.message)
        self.assertNotEqual(bad.exception.request_id, missing.exception.request_id)

    def test_one_connection_serves_every_call(self) -> None:
        with GraftClient(self.graft.base_url) as graft:
            graft.health()
            first = graft._connection.sock.getsockname()
            for _ in range(5):
                graft.count("apartment", "chair")
            self.assertEqual(graft._connection.sock.getsockname(), first, "the same local port: one connection")
        self.assertIsNone(graft._connection, "the with block closed it")


class ReadmeExample(ServerFixture):
    """The README's Python example, run as written against the real server."""

    def test_the_readme_example_runs(self) -> None:
        readme = (Path(__file__).resolve().parents[3] / "README.md").read_text(encoding="utf-8")
        section = readme[readme.index("## Python client"):]
        example = section[section.index("```python\n") + len("```python\n"):section.index("```\n", section.index("```python"))]
        self.assertIn('"http://127.0.0.1:8080"', example)
        script = example.replace('"http://127.0.0.1:8080"', repr(self.graft.base_url))
        done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60,
                              env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])})
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout, "5\n")


class KeyedServer(ServerFixture):
    """Inbound API keys: GRAFT_API_KEY is the client's default key."""

    extra_env = {"GRAFT_API_KEYS": "py-api-key"}

    @classmethod
    def setUpClass(cls) -> None:
        os.environ["GRAFT_API_KEY"] = "py-api-key"  # the fixture's own client reads it
        try:
            super().setUpClass()
        finally:
            del os.environ["GRAFT_API_KEY"]

    def test_the_key_comes_from_the_environment_and_a_wrong_one_is_refused(self) -> None:
        self.assertEqual(self.graft.api_key, "py-api-key")
        self.assertEqual(self.graft.count("apartment", "chair")["result"]["classes"][0]["count"], 5)
        with self.assertRaises(AuthenticationError) as refused, GraftClient(self.graft.base_url, api_key="wrong") as other:
            other.count("apartment", "chair")
        self.assertEqual(refused.exception.status, 401)
        self.assertEqual(refused.exception.type, "authentication_error")


class AgentLoopExample(ServerFixture):
    """examples/agent_loop.py end to end: the real server runs the tool the mock model picks."""

    def test_the_model_picks_a_tool_graft_runs_it_and_the_model_answers(self) -> None:
        mock_binary = _required_env("GRAFT_MOCK_MODEL_BINARY")
        mock = subprocess.Popen([mock_binary, "--port", "0", "--model", "mock-vlm"], stdout=subprocess.PIPE,
                                stderr=subprocess.DEVNULL)
        self.addCleanup(mock.wait, 10)
        self.addCleanup(mock.terminate)
        self.addCleanup(mock.stdout.close)
        line = mock.stdout.readline().decode()  # "listening on PORT"
        model_url = f"http://127.0.0.1:{int(line.split()[-1])}"
        script = [{"tool_call": {"name": "distance", "arguments": {"class_a": "sofa", "class_b": "tv"}}},
                  {"text": "About 2 metres."}]
        urllib.request.urlopen(urllib.request.Request(model_url + "/_mock/script", json.dumps(script).encode(),
                                                      {"Content-Type": "application/json"}), timeout=10).close()
        sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
        import agent_loop

        reply = agent_loop.run(self.graft, model_url + "/v1", "mock-vlm", "apartment",
                               "How far is the sofa from the tv?")
        self.assertEqual(reply, "About 2 metres.")
        with urllib.request.urlopen(model_url + "/_mock/requests", timeout=10) as r:
            recorded = json.loads(r.read())
        chats = [q for q in recorded["requests"] if q.get("path") == "/v1/chat/completions"]
        self.assertEqual(len(chats), 2)
        offered = [t["function"]["name"] for t in chats[0]["body"]["tools"]]
        self.assertEqual(offered, ["count", "size", "distance", "proximity", "room"])
        tool_turn = chats[1]["body"]["messages"][-1]
        self.assertEqual(tool_turn["role"], "tool")
        expected = self.graft.distance("apartment", "sofa", "tv")["result"]
        self.assertEqual(json.loads(tool_turn["content"]), expected)


class BusyModel(ServerFixture):
    """The model gate full (model.max_concurrent 1, model.max_queue 0): the second answer gets a
    429 with Retry-After, and the client waits it out and is answered."""

    @classmethod
    def setUpClass(cls) -> None:
        cls.mock = subprocess.Popen([_required_env("GRAFT_MOCK_MODEL_BINARY"), "--port", "0", "--model", "mock-vlm"],
                                    stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        cls.model_url = f"http://127.0.0.1:{int(cls.mock.stdout.readline().decode().split()[-1])}"
        cls.extra_args = ["--set", f"model.base_url={cls.model_url}/v1", "--set", "model.model=mock-vlm",
                          "--set", "model.max_concurrent=1", "--set", "model.max_queue=0"]
        super().setUpClass()

    @classmethod
    def tearDownClass(cls) -> None:
        super().tearDownClass()
        cls.mock.terminate()
        cls.mock.wait(timeout=10)
        cls.mock.stdout.close()

    def mock_call(self, path: str, body=None):
        data = json.dumps(body).encode() if body is not None else None
        request = urllib.request.Request(self.model_url + path, data, {"Content-Type": "application/json"})
        with urllib.request.urlopen(request, timeout=10) as reply:
            return json.loads(reply.read() or b"null")

    def test_a_full_model_gate_is_waited_out(self) -> None:
        self.mock_call("/_mock/script", [{"fault": "delay", "ms": 1500, "text": "The sofa is grey."},
                                         {"text": "The sofa is blue."}])
        first: dict = {}
        question = "What color is the sofa?"
        holder = threading.Thread(target=lambda: first.update(self.graft.answer("apartment", question, backbone="mllm")))
        with GraftClient(self.graft.base_url, timeout_s=30) as other:
            holder.start()
            while not [r for r in self.mock_call("/_mock/requests")["requests"] if r["path"] == "/v1/chat/completions"]:
                time.sleep(0.02)  # the first answer holds the model's one place
            second = other.answer("apartment", question, backbone="mllm")
        holder.join(30)
        self.assertEqual(first["answer_text"], "The sofa is grey.")
        self.assertEqual(second["answer_text"], "The sofa is blue.")
        with urllib.request.urlopen(self.graft.base_url + "/metrics", timeout=10) as reply:
            metrics = reply.read().decode()
        self.assertRegex(metrics, r'graft_http_requests_total\{route="/v1/answer",status="429"\} [1-9]',
                         "the second answer was refused with 429 before it was answered")
        with GraftClient(self.graft.base_url, max_retries=0) as impatient:
            self.mock_call("/_mock/script", [{"fault": "delay", "ms": 1500, "text": "late"}])
            holder = threading.Thread(target=lambda: self.graft.answer("apartment", question, backbone="mllm"))
            holder.start()
            while len([r for r in self.mock_call("/_mock/requests")["requests"]
                       if r["path"] == "/v1/chat/completions"]) < 3:
                time.sleep(0.02)
            with self.assertRaises(RateLimitError) as refused:
                impatient.answer("apartment", question, backbone="mllm")
            holder.join(30)
        self.assertGreaterEqual(refused.exception.retry_after, 1)
        self.assertIn("model.max_concurrent", refused.exception.message)


class LiveScenes(ServerFixture):
    """put_scene / delete_scene / reload with an admin key, and the versions replies carry."""

    data_dir = tempfile.mkdtemp(prefix="graft_py_live_")
    extra_args = ["--set", f"live.data_dir={data_dir}"]
    extra_env = {"GRAFT_ADMIN_KEYS": "py-admin-key"}

    def test_put_replace_delete_with_versions(self) -> None:
        admin = GraftClient(self.graft.base_url, admin_key="py-admin-key", timeout_s=30)
        self.addCleanup(admin.close)
        graph = self.graft.scene_graph("apartment")
        created = admin.put_scene("copy", graph)
        self.assertTrue(created["created"])
        version = created["scene_version"]
        self.assertRegex(version, r"^1-[0-9a-f]{16}$")
        self.assertEqual(self.graft.count("copy", "chair")["scene_version"], version)
        self.assertEqual(self.graft.scenes()["scenes"][0]["version"].split("-")[0], "1")

        with self.assertRaises(PreconditionFailedError) as stale:
            admin.put_scene("copy", graph, if_match="1-0000000000000000")
        self.assertEqual((stale.exception.status, stale.exception.type), (412, "precondition_failed_error"))
        self.assertEqual(stale.exception.details["scene_version"], version)
        replaced = admin.put_scene("copy", graph, if_match=version)
        self.assertEqual(replaced["scene_version"].split("-"), ["2", version.split("-")[1]])

        with self.assertRaises(ConflictError) as unowned:
            admin.put_scene("apartment", graph)
        self.assertEqual(unowned.exception.status, 409)
        with self.assertRaises(AuthenticationError) as keyless:
            self.graft.put_scene("copy", graph)
        self.assertEqual(keyless.exception.status, 401)

        self.assertEqual(admin.delete_scene("copy")["scene_version"], replaced["scene_version"])
        with self.assertRaises(NotFoundError) as gone:
            self.graft.scene("copy")
        self.assertEqual(gone.exception.status, 404)
        self.assertEqual(admin.reload()["unchanged"], ["apartment"])

    def test_tar_upload_serves_its_images(self) -> None:
        import io
        import tarfile
        admin = GraftClient(self.graft.base_url, admin_key="py-admin-key", timeout_s=30)
        self.addCleanup(admin.close)
        graph = self.graft.scene_graph("apartment")
        image = self.graft.frame_image("apartment", graph["frames"][0]["index"])
        self.assertEqual(image.scene_version, self.graft.scene("apartment")["version"])
        archive = io.BytesIO()
        with tarfile.open(fileobj=archive, mode="w") as tar:
            for name, data in (("scene.json", json.dumps(graph).encode()), (graph["frames"][0]["image"], image.data)):
                info = tarfile.TarInfo(name)
                info.size = len(data)
                tar.addfile(info, io.BytesIO(data))
        created = admin.put_scene("tarred", archive.getvalue())
        served = self.graft.frame_image("tarred", graph["frames"][0]["index"])
        self.assertEqual(served.data, image.data)
        self.assertEqual(served.scene_version, created["scene_version"])


if __name__ == "__main__":
    unittest.main()
