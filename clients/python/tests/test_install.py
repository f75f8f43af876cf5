"""`pip install clients/python` as users run it, offline (--no-index) and with pip's default
build isolation, through the package's own PEP 517 backend: in a plain venv (then editable, and
from the sdist), under pyenv's Pythons (3.11, and 3.9 without tomllib), and with --user
--break-system-packages on Debian's /usr/bin/python3. --user installs go to a temporary
PYTHONUSERBASE, so no interpreter is changed. A variant whose Python is absent is skipped
with the reason."""

import glob
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import unittest
import zipfile
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
PYENV_ROOT = Path(os.environ.get("PYENV_ROOT", Path.home() / ".pyenv"))
DEBIAN_PYTHON = Path("/usr/bin/python3")


def pyenv_python(minor: str) -> str:
    """pyenv's newest CPython 3.<minor>, or '' when pyenv has none."""
    found = sorted(glob.glob(str(PYENV_ROOT / "versions" / f"3.{minor}.*" / "bin" / f"python3.{minor}")),
                   key=lambda p: [int(x) for x in Path(p).parents[1].name.split(".")])
    return found[-1] if found else ""


class OfflineInstall(unittest.TestCase):
    def setUp(self) -> None:
        self.work = Path(tempfile.mkdtemp(prefix="graft_py_install_"))
        self.addCleanup(shutil.rmtree, self.work, True)
        # A copy: whatever a build writes never lands in the source tree.
        self.source = self.work / "python"
        shutil.copytree(PACKAGE, self.source, ignore=shutil.ignore_patterns("__pycache__"))

    def run_ok(self, *command: str, env: dict = None) -> str:
        done = subprocess.run(list(command), capture_output=True, text=True, timeout=300, cwd=self.work,
                              env={"PATH": os.environ.get("PATH", ""), "PIP_DISABLE_PIP_VERSION_CHECK": "1",
                                   "PIP_NO_INPUT": "1", **(env or {})})
        self.assertEqual(done.returncode, 0, f"{' '.join(command)}\n{done.stdout}\n{done.stderr}")
        return done.stdout

    def require(self, python: str, what: str) -> None:
        if not python or not Path(python).exists():
            self.skipTest(f"{what} is not installed here")
        if subprocess.run([python, "-m", "pip", "--version"], capture_output=True).returncode != 0:
            if os.environ.get("CI") and python == str(DEBIAN_PYTHON):
                self.fail("pip is missing (python3-pip); scripts/install-deps.sh installs it")
            self.skipTest(f"{what} has no pip")

    def imported_from(self, python: str, env: dict = None) -> str:
        return self.run_ok(python, "-c", "import graft_client, graft_client.types; print(graft_client.__file__)",
                           env=env).strip()

    def install_user(self, python: str, *extra: str) -> None:
        base = {"PYTHONUSERBASE": str(self.work / "userbase")}
        self.run_ok(python, "-m", "pip", "install", "--user", "--no-index", *extra, str(self.source), env=base)
        where = self.imported_from(python, env=base)
        self.assertTrue(where.startswith(str(self.work / "userbase")), where)
        self.assertTrue((Path(where).parent / "py.typed").exists())

    def test_a_plain_venv(self) -> None:
        venv = self.work / "venv"
        done = subprocess.run([sys.executable, "-m", "venv", str(venv)], capture_output=True, text=True)
        if done.returncode != 0:
            if os.environ.get("CI"):
                self.fail(f"no venv with pip (python3-venv; scripts/install-deps.sh installs it): {done.stderr}")
            self.skipTest(f"{sys.executable} makes no venv with pip (python3-venv): {done.stderr.strip()}")
        python = str(venv / "bin" / "python")
        self.run_ok(python, "-m", "pip", "install", "--no-index", str(self.source))
        self.assertTrue(self.imported_from(python).startswith(str(venv)))
        shown = self.run_ok(python, "-m", "pip", "show", "--files", "graft-client")
        self.assertIn("Version: 0.2.0", shown)
        self.assertIn("graft_client/client.py", shown)
        # RECORD lists every file: the uninstall leaves nothing behind.
        self.run_ok(python, "-m", "pip", "uninstall", "--yes", "graft-client")
        self.assertEqual(list(venv.glob("lib/python*/site-packages/graft_client*")), [])

        # Editable: the package is imported from the source folder itself.
        self.run_ok(python, "-m", "pip", "install", "--no-index", "--editable", str(self.source))
        self.assertEqual(self.imported_from(python), str(self.source / "graft_client" / "__init__.py"))
        self.run_ok(python, "-m", "pip", "uninstall", "--yes", "graft-client")

        # The sdist the backend writes installs too.
        sys.path.insert(0, str(self.source / "build_backend"))
        try:
            import graft_build
            sdist = graft_build.build_sdist(str(self.work))
            wheel = graft_build.build_wheel(str(self.work))
        finally:
            sys.path.pop(0)
            sys.modules.pop("graft_build", None)
        with tarfile.open(self.work / sdist) as archive:
            self.assertIn("graft_client-0.2.0/PKG-INFO", archive.getnames())
        with zipfile.ZipFile(self.work / wheel) as archive:
            record = archive.read("graft_client-0.2.0.dist-info/RECORD").decode()
            self.assertEqual(sorted(line.split(",")[0] for line in record.splitlines()), sorted(archive.namelist()))
        self.run_ok(python, "-m", "pip", "install", "--no-index", str(self.work / sdist))
        self.assertTrue(self.imported_from(python).startswith(str(venv)))

    def test_pyenv_python_3_11(self) -> None:
        python = pyenv_python("11")
        self.require(python, f"pyenv's Python 3.11 (under {PYENV_ROOT})")
        self.install_user(python)

    def test_pyenv_python_3_9_without_tomllib(self) -> None:
        python = pyenv_python("9")
        self.require(python, f"pyenv's Python 3.9 (under {PYENV_ROOT})")
        self.install_user(python)

    def test_debian_python_with_user_and_break_system_packages(self) -> None:
        self.require(str(DEBIAN_PYTHON), "Debian's python3")
        self.install_user(str(DEBIAN_PYTHON), "--break-system-packages")


if __name__ == "__main__":
    unittest.main()
