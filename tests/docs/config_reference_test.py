"""docs/CONFIGURATION.md against the settings it is generated from.

The repository's page must be exactly what scripts/config-reference.py writes,
the check must catch a stale page, and every setting of config/graft.json
must have its row."""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ARGS = None


def run(*extra):
    return subprocess.run([sys.executable, os.path.join(ARGS.repo, "scripts", "config-reference.py"), *extra],
                          capture_output=True, text=True)


def leaf_settings(document, schema, prefix=""):
    """Dotted names of every setting: a section's members, down to the values."""
    for key, node in schema["properties"].items():
        if node.get("type") == "object" and "properties" in node:
            yield from leaf_settings(document[key], node, prefix + key + ".")
        else:
            yield prefix + key


class ConfigurationReference(unittest.TestCase):
    def setUp(self):
        self.temp = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.temp)
        self.doc = os.path.join(ARGS.repo, "docs", "CONFIGURATION.md")
        self.schema = os.path.join(ARGS.repo, "openapi", "config.schema.json")
        self.config = os.path.join(ARGS.repo, "config", "graft.json")

    def copy(self, path):
        target = os.path.join(self.temp, os.path.basename(path))
        shutil.copy(path, target)
        return target

    def test_the_page_is_what_the_generator_writes(self):
        done = run("--check")
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)

    def test_a_stale_page_fails_the_check_with_a_diff(self):
        doc = self.copy(self.doc)
        with open(doc, encoding="utf-8") as f:
            text = f.read()
        with open(doc, "w", encoding="utf-8") as f:
            f.write(text.replace("| `server.port` | integer | `8080` |", "| `server.port` | integer | `8081` |"))
        done = run("--check", "--doc", doc)
        self.assertEqual(done.returncode, 1)
        self.assertIn("+| `server.port` | integer | `8080` |", done.stdout)
        self.assertIn("is stale", done.stderr)

    def test_a_changed_default_makes_the_page_stale_and_writing_fixes_it(self):
        config = self.copy(self.config)
        doc = self.copy(self.doc)
        with open(config, encoding="utf-8") as f:
            settings = json.load(f)
        settings["answer"]["max_k"] = 48
        with open(config, "w", encoding="utf-8") as f:
            json.dump(settings, f)
        self.assertEqual(run("--check", "--config", config, "--doc", doc).returncode, 1)
        self.assertEqual(run("--config", config, "--doc", doc).returncode, 0)
        self.assertEqual(run("--check", "--config", config, "--doc", doc).returncode, 0)
        with open(doc, encoding="utf-8") as f:
            self.assertIn("| `answer.max_k` | integer | `48` | 1 .. 1000 |", f.read())

    def test_every_setting_has_a_row_with_its_default_and_range(self):
        with open(self.schema, encoding="utf-8") as f:
            schema = json.load(f)
        with open(self.config, encoding="utf-8") as f:
            config = json.load(f)
        generated = run("--stdout").stdout
        names = list(leaf_settings(config, schema))
        self.assertGreater(len(names), 80)
        for name in names:
            self.assertEqual(generated.count(f"| `{name}` |"), 1, name)
        self.assertIn("| `limits.scene_json.max_depth` | integer | `64` | 2 .. 100,000 |", generated)
        self.assertIn("| `live.store` | string | `\"local\"` | `local` \\| `redis` |", generated)

    def test_the_prose_around_the_tables_is_kept(self):
        doc = self.copy(self.doc)
        with open(doc, encoding="utf-8") as f:
            text = f.read()
        with open(doc, "w", encoding="utf-8") as f:
            f.write("# A new title\n" + text.split("\n", 1)[1])
        self.assertEqual(run("--doc", doc).returncode, 0)
        with open(doc, encoding="utf-8") as f:
            self.assertTrue(f.read().startswith("# A new title\n"))
        self.assertEqual(run("--check", "--doc", doc).returncode, 0)


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--repo", required=True)
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
