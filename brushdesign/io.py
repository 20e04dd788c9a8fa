"""Writing outputs safely: atomic files, guarded folders, safe names, stable JSON.

Every file the tool writes goes through :class:`OutputDir`, which

* refuses a folder holding files the tool did not write (unless ``force``),
  and with ``force`` replaces only the tool's own files;
* writes each file atomically (temporary file in the same folder, then
  ``os.replace``), so an interrupted run leaves the previous outputs intact;
* records what it wrote in a manifest (``.brushdesign-manifest.json``).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import tempfile
from pathlib import Path

from brushdesign.errors import NonFiniteOutputError, OutputError

MANIFEST = ".brushdesign-manifest.json"
_SAFE = re.compile(r"[^A-Za-z0-9._-]+")


def safe_name(name: str, default: str = "design") -> str:
    """A file-system-safe version of a user-given name (no separators, no ``..``).

    Examples
    --------
    >>> safe_name("../../etc/passwd")
    'etc-passwd'
    >>> safe_name("<script>alert(1)</script>")
    'script-alert-1-script'
    """
    cleaned = _SAFE.sub("-", name).strip("-.")
    cleaned = re.sub(r"-{2,}", "-", cleaned)
    cleaned = re.sub(r"\.{2,}", ".", cleaned)
    return cleaned[:80] or default


def _check_finite(obj: object, path: str = "") -> None:
    if isinstance(obj, float) and not math.isfinite(obj):
        raise NonFiniteOutputError(
            f"refusing to write a non-finite number ({obj!r}) at {path or 'top level'} "
            "in JSON output")
    if isinstance(obj, dict):
        for key, value in obj.items():
            _check_finite(value, f"{path}.{key}" if path else str(key))
    elif isinstance(obj, (list, tuple)):
        for i, value in enumerate(obj):
            _check_finite(value, f"{path}[{i}]")


def dumps_json(obj: object) -> str:
    """Stable JSON text: fixed key order as given, 2-space indent, no NaN, newline at end.

    Raises
    ------
    NonFiniteOutputError
        For a NaN or infinity anywhere in ``obj`` (also a ``ValueError``), naming its path.
    """
    _check_finite(obj)
    return json.dumps(obj, indent=2, allow_nan=False, ensure_ascii=False) + "\n"


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (same-folder temporary file, then rename)."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    renamed = False
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
        renamed = True
    finally:
        if not renamed:  # failed or interrupted: the previous file stays, no temporary is left
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """UTF-8 text version of :func:`atomic_write_bytes`."""
    atomic_write_bytes(path, text.encode("utf-8"))


class OutputDir:
    """A folder the tool writes into, guarded against clobbering foreign files.

    Parameters
    ----------
    path : path-like
    force : bool
        Allow writing into a folder that holds files the tool did not write
        (those files are still never replaced or deleted).

    Raises
    ------
    OutputError
        If the path is a file, or holds foreign files and ``force`` is false.
    """

    def __init__(self, path: str | os.PathLike[str], force: bool = False) -> None:
        self.path = Path(path)
        self.force = force
        if self.path.exists() and not self.path.is_dir():
            raise OutputError(f"{self.path}: output path exists and is not a folder")
        try:
            self.owned = self._read_manifest()
            foreign = self.foreign_files()
        except OSError as exc:
            raise OutputError(f"{self.path}: cannot read the output folder: "
                              f"{exc.strerror or exc}") from None
        if foreign and not force:
            shown = ", ".join(sorted(foreign)[:3]) + (" ..." if len(foreign) > 3 else "")
            raise OutputError(
                f"{self.path}: folder holds files brushdesign did not write ({shown}); "
                "choose another folder with -o or pass --force"
            )
        self.written: list[str] = []

    def _read_manifest(self) -> set[str]:
        manifest = self.path / MANIFEST
        if not manifest.is_file():
            return set()
        try:
            data = json.loads(manifest.read_text("utf-8"))
            return {str(name) for name in data.get("files", [])}
        except (OSError, ValueError, AttributeError):
            return set()

    def foreign_files(self) -> set[str]:
        """Entries of the folder the tool did not write (sub-folders it made excepted)."""
        if not self.path.is_dir():
            return set()
        out = set()
        for entry in sorted(self.path.iterdir()):
            if entry.name == MANIFEST or entry.name in self.owned:
                continue
            if entry.name.startswith(".") and entry.name.endswith(".tmp"):
                continue  # a temporary file of an interrupted run of ours
            out.add(entry.name)
        return out

    def file(self, name: str) -> Path:
        """The path of an output file, checked to be a plain name inside the folder."""
        if name != safe_name(name) or name in (MANIFEST, ".", ".."):
            raise OutputError(f"{name!r} is not a safe output file name")
        path = self.path / name
        if path.exists() and name not in self.owned:
            raise OutputError(f"{path}: exists and was not written by brushdesign; not replaced")
        return path

    def write_bytes(self, name: str, data: bytes) -> Path:
        """Write one file atomically and record it in the manifest.

        Raises
        ------
        OutputError
            For an unsafe name, a foreign file or a folder in the way, or a write the
            operating system refuses (permissions, full disk, a file where a folder
            should be).
        """
        path = self.file(name)
        if path.is_dir():
            raise OutputError(f"{path}: is a folder, expected a file to write")
        try:
            atomic_write_bytes(path, data)
            self._record(name)
        except OSError as exc:
            raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
        return path

    def write_text(self, name: str, text: str) -> Path:
        """UTF-8 text version of :meth:`write_bytes`."""
        return self.write_bytes(name, text.encode("utf-8"))

    def write_json(self, name: str, obj: object) -> Path:
        """Stable JSON version of :meth:`write_bytes` (see :func:`dumps_json`)."""
        return self.write_text(name, dumps_json(obj))

    def subdir(self, name: str) -> OutputDir:
        """A guarded sub-folder, recorded as the tool's own."""
        sub = OutputDir(self.file(name), force=self.force)
        try:
            self._record(name)
        except OSError as exc:
            raise OutputError(f"{self.path}: cannot write: {exc.strerror or exc}") from None
        return sub

    def _record(self, name: str) -> None:
        if name not in self.owned:
            self.owned.add(name)
        if name not in self.written:
            self.written.append(name)
        atomic_write_text(self.path / MANIFEST,
                          dumps_json({"tool": "brushdesign", "files": sorted(self.owned)}))
