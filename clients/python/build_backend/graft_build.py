"""The package's own PEP 517 build backend, standard library only: `pip install clients/python`
needs no setuptools or wheel, so it installs offline in a plain venv, under any CPython 3.9+ and
on Debian's python3. It reads [project] from pyproject.toml and packs the `graft_client`
package into a pure-Python wheel (METADATA, WHEEL, RECORD) or an sdist; editable installs are
a .pth file pointing at this folder."""

import base64
import hashlib
import io
import json
import tarfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "graft_client"
SDIST_FILES = ["pyproject.toml", "README.md", "build_backend/graft_build.py"]


def _project() -> dict:
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    try:
        import tomllib
    except ImportError:  # before 3.11
        return _one_line_table(text, "project")
    return tomllib.loads(text)["project"]


def _one_line_table(text: str, table: str) -> dict:
    """A TOML table whose values are one-line strings and arrays of strings (all [project]
    here holds), read without tomllib; anything else is refused, never misread."""
    values, inside = {}, False
    for number, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if line.startswith("["):
            inside = line == f"[{table}]"
        elif inside and line and not line.startswith("#"):
            key, _, value = (part.strip() for part in line.partition("="))
            try:
                values[key] = json.loads(value)  # a basic string or array of them is JSON too
            except ValueError:
                raise ValueError(f"pyproject.toml:{number}: not a one-line string or array: {line}") from None
    return values


def get_requires_for_build_wheel(config_settings=None) -> list:
    return []  # the standard library is enough


get_requires_for_build_sdist = get_requires_for_build_editable = get_requires_for_build_wheel


def _names() -> tuple:
    project = _project()
    return project, project["name"].replace("-", "_"), project["version"]


def _metadata(project: dict) -> str:
    lines = ["Metadata-Version: 2.1", f"Name: {project['name']}", f"Version: {project['version']}",
             f"Summary: {project.get('description', '')}"]
    if "requires-python" in project:
        lines.append(f"Requires-Python: {project['requires-python']}")
    lines += [f"Requires-Dist: {d}" for d in project.get("dependencies", [])]
    readme = ROOT / project.get("readme", "README.md")
    if readme.is_file():
        lines += ["Description-Content-Type: text/markdown", "", readme.read_text(encoding="utf-8")]
    return "\n".join(lines) + "\n"


def _dist_info(project: dict, name: str, version: str) -> dict:
    info = f"{name}-{version}.dist-info"
    return {f"{info}/METADATA": _metadata(project).encode(),
            f"{info}/WHEEL": b"Wheel-Version: 1.0\nGenerator: graft_build\nRoot-Is-Purelib: true\nTag: py3-none-any\n",
            f"{info}/top_level.txt": f"{PACKAGE}\n".encode()}


def _entry(path: str) -> zipfile.ZipInfo:
    entry = zipfile.ZipInfo(path, (1980, 1, 1, 0, 0, 0))  # the same bytes from every build
    entry.external_attr = 0o644 << 16
    entry.compress_type = zipfile.ZIP_DEFLATED
    return entry


def _write_wheel(directory: str, files: dict) -> str:
    _, name, version = _names()
    wheel = f"{name}-{version}-py3-none-any.whl"
    record_name = f"{name}-{version}.dist-info/RECORD"
    rows = []
    with zipfile.ZipFile(Path(directory) / wheel, "w", zipfile.ZIP_DEFLATED) as archive:
        for path, data in files.items():
            archive.writestr(_entry(path), data)
            digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
            rows.append(f"{path},sha256={digest},{len(data)}")
        rows.append(f"{record_name},,")
        archive.writestr(_entry(record_name), "\n".join(rows) + "\n")
    return wheel


def _package_files() -> list:
    return sorted(p for p in (ROOT / PACKAGE).rglob("*")
                  if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc")


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None) -> str:
    project, name, version = _names()
    files = {p.relative_to(ROOT).as_posix(): p.read_bytes() for p in _package_files()}
    return _write_wheel(wheel_directory, {**files, **_dist_info(project, name, version)})


def build_editable(wheel_directory, config_settings=None, metadata_directory=None) -> str:
    project, name, version = _names()
    return _write_wheel(wheel_directory, {f"{name}.pth": f"{ROOT}\n".encode(), **_dist_info(project, name, version)})


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None) -> str:
    project, name, version = _names()
    for path, data in _dist_info(project, name, version).items():
        (Path(metadata_directory) / path).parent.mkdir(parents=True, exist_ok=True)
        (Path(metadata_directory) / path).write_bytes(data)
    return f"{name}-{version}.dist-info"


prepare_metadata_for_build_editable = prepare_metadata_for_build_wheel


def build_sdist(sdist_directory, config_settings=None) -> str:
    project, name, version = _names()
    base = f"{name}-{version}"
    paths = [ROOT / f for f in SDIST_FILES if (ROOT / f).is_file()] + _package_files()
    with tarfile.open(Path(sdist_directory) / f"{base}.tar.gz", "w:gz", format=tarfile.PAX_FORMAT) as archive:
        for path in paths:
            archive.add(path, f"{base}/{path.relative_to(ROOT).as_posix()}", recursive=False)
        pkg_info = _metadata(project).encode()
        entry = tarfile.TarInfo(f"{base}/PKG-INFO")
        entry.size = len(pkg_info)
        archive.addfile(entry, io.BytesIO(pkg_info))
    return f"{base}.tar.gz"
