"""Writing outputs safely: atomic files, guarded folders, safe names, stable JSON.

Every file the tool writes goes through :class:`OutputDir`, which

* refuses a folder holding files the tool did not write (unless ``force``),
  and with ``force`` replaces only the tool's own files;
* writes each file atomically (temporary file in the same folder, then
  ``os.replace``), so an interrupted run leaves the previous outputs intact;
* records what it wrote in a manifest (``.brushdesign-manifest.json``): the tool, a
  format number and the SHA-256 of every file, so a file whose bytes changed since, or
  a hand-written manifest, does not make a user's file the tool's own;
* holds a lock on the folder while it is in use, so two runs never write into one
  folder at once (the second waits briefly, then refuses).

Inputs are read through :func:`read_limited`: regular files only, never more than
the size limit plus one byte, never blocking on a FIFO or a device.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import math
import os
import re
import stat
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from brushdesign.errors import BusyError, NonFiniteOutputError, OutputError, printable

__all__ = [
    "MANIFEST",
    "OutputDir",
    "atomic_write_bytes",
    "atomic_write_text",
    "dumps_json",
    "printable",
    "read_limited",
    "safe_name",
    "sha256_bytes",
]

MANIFEST = ".brushdesign-manifest.json"
#: Version of the manifest layout (1 was a bare list of names, trusted no more).
MANIFEST_FORMAT = 2
#: Seconds a run waits for another run to release an output folder (env
#: ``BRUSHDESIGN_LOCK_WAIT`` overrides).
LOCK_WAIT_S = 10.0
_FOLDER = "folder"
_SAFE = re.compile(r"[^A-Za-z0-9._-]+")


def read_limited(
    path: str | os.PathLike[str], limit: int, fail: Callable[[str], Exception]
) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes.

    The file is opened without blocking (a FIFO with no writer does not hang), checked
    to be a regular file on the open descriptor (no device, FIFO or socket), and read
    for at most ``limit + 1`` bytes whatever its reported size.

    Parameters
    ----------
    path : path-like
    limit : int     largest size accepted [bytes]
    fail : callable  builds the error to raise from a plain-words reason

    Raises
    ------
    Exception
        ``fail(reason)`` for a missing, unreadable, special or too large file.
    """
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise fail("no such file") from None
    except IsADirectoryError:
        raise fail("is a directory, expected a file") from None
    except OSError as exc:
        raise fail(f"cannot read file: {exc.strerror or exc}") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise fail("is a directory, expected a file")
        if not stat.S_ISREG(info.st_mode):
            raise fail("is not a regular file (a device, FIFO or socket); give a file")
        if info.st_size > limit:
            raise fail(f"file is too large ({info.st_size} bytes, limit {limit})")
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, min(1 << 20, limit + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > limit:
            raise fail(f"file is too large (more than {limit} bytes)")
        return b"".join(chunks)
    except OSError as exc:
        raise fail(f"cannot read file: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


def sha256_bytes(data: bytes) -> str:
    """Hex SHA-256 of bytes."""
    return hashlib.sha256(data).hexdigest()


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
            "in JSON output"
        )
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


#: Output folders this process holds locked: real path -> [descriptor, users].
_LOCKS: dict[str, list[int]] = {}


def _lock_folder(path: Path) -> str:
    """Take the process's lock on an existing folder (shared by its OutputDirs).

    Raises
    ------
    BusyError
        When another process still holds it after :data:`LOCK_WAIT_S`.
    """
    key = os.path.realpath(path)
    held = _LOCKS.get(key)
    if held is not None:
        held[1] += 1
        return key
    try:
        import fcntl
    except ImportError:  # pragma: no cover - no advisory locks on this platform
        return key
    fd = os.open(key, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0) | getattr(os, "O_CLOEXEC", 0))
    try:
        wait = float(os.environ.get("BRUSHDESIGN_LOCK_WAIT", LOCK_WAIT_S))
    except ValueError:
        wait = LOCK_WAIT_S
    deadline = time.monotonic() + max(wait, 0.0)
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            break
        except BlockingIOError:
            if time.monotonic() >= deadline:
                os.close(fd)
                raise BusyError(
                    f"{printable(str(path))}: another brushdesign run is writing "
                    "here; wait for it to finish or choose another folder with -o"
                ) from None
            time.sleep(0.1)
        except OSError:  # a file system without locks: go on unlocked
            break
    _LOCKS[key] = [fd, 1]
    return key


def _unlock_folder(key: str) -> None:
    held = _LOCKS.get(key)
    if held is None:
        return
    held[1] -= 1
    if held[1] <= 0:
        del _LOCKS[key]
        with contextlib.suppress(OSError):
            os.close(held[0])  # closing the descriptor releases the lock


class OutputDir:
    """A folder the tool writes into, guarded against clobbering foreign files.

    The folder is created and locked on construction (released by :meth:`close`,
    at the end of a ``with`` block or when the process ends); a second run that
    opens the same folder waits up to :data:`LOCK_WAIT_S` seconds, then refuses.
    A file counts as the tool's own only when the manifest (format
    :data:`MANIFEST_FORMAT`, ``"tool": "brushdesign"``) lists it with the SHA-256
    of its current bytes.

    Parameters
    ----------
    path : path-like
    force : bool
        Allow writing into a folder that holds files the tool did not write
        (those files are still never replaced or deleted).

    Raises
    ------
    OutputError
        If the path is a file, cannot be created, or holds foreign files and
        ``force`` is false.
    BusyError
        If another run holds the folder.
    """

    def __init__(self, path: str | os.PathLike[str], force: bool = False) -> None:
        self.path = Path(path)
        self.force = force
        self._lock: str | None = None
        shown = printable(str(self.path))
        try:
            if self.path.exists() and not self.path.is_dir():
                raise OutputError(f"{shown}: output path exists and is not a folder")
            self.path.mkdir(parents=True, exist_ok=True)
            self._lock = _lock_folder(self.path)
            self.hashes = self._read_manifest()
            foreign = self.foreign_files()
        except OSError as exc:
            self.close()
            raise OutputError(
                f"{shown}: cannot use the output folder: {exc.strerror or exc}"
            ) from None
        except BaseException:
            self.close()
            raise
        if foreign and not force:
            self.close()
            listed = ", ".join(printable(n) for n in sorted(foreign)[:3])
            listed += " ..." if len(foreign) > 3 else ""
            raise OutputError(
                f"{shown}: folder holds files brushdesign did not write ({listed}); "
                "choose another folder with -o or pass --force"
            )
        self.written: list[str] = []

    @property
    def owned(self) -> set[str]:
        """Names the tool wrote and that still hold the bytes it wrote."""
        return set(self.hashes)

    def close(self) -> None:
        """Release the folder's lock (writing afterwards is not guarded against other runs)."""
        if self._lock is not None:
            _unlock_folder(self._lock)
            self._lock = None

    def __enter__(self) -> OutputDir:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        with contextlib.suppress(Exception):
            self.close()

    def _read_manifest(self) -> dict[str, str]:
        """The manifest's entries that still match the folder (name -> SHA-256 or 'folder')."""
        manifest = self.path / MANIFEST
        if not manifest.is_file():
            return {}
        try:
            data = json.loads(read_limited(manifest, 1 << 20, OutputError).decode("utf-8"))
        except (OutputError, ValueError):
            return {}
        if (
            not isinstance(data, dict)
            or data.get("tool") != "brushdesign"
            or data.get("format") != MANIFEST_FORMAT
            or not isinstance(data.get("files"), dict)
        ):
            return {}  # an old or hand-written manifest vouches for nothing
        out: dict[str, str] = {}
        for name, digest in data["files"].items():
            if not isinstance(name, str) or name != safe_name(name) or not isinstance(digest, str):
                continue
            entry = self.path / name
            if digest == _FOLDER:
                if entry.is_dir() and not entry.is_symlink():
                    out[name] = digest
            elif entry.is_file() and not entry.is_symlink() and self._digest(entry) == digest:
                out[name] = digest
        return out

    @staticmethod
    def _digest(path: Path) -> str | None:
        try:
            digest = hashlib.sha256()  # hashlib.file_digest is Python 3.11+
            with open(path, "rb") as handle:
                for chunk in iter(lambda: handle.read(1 << 20), b""):
                    digest.update(chunk)
            return digest.hexdigest()
        except OSError:
            return None

    def foreign_files(self) -> set[str]:
        """Entries of the folder the tool did not write (sub-folders it made excepted)."""
        if not self.path.is_dir():
            return set()
        out = set()
        for entry in sorted(self.path.iterdir()):
            if entry.name == MANIFEST or entry.name in self.hashes:
                continue
            if entry.name.startswith(".") and entry.name.endswith(".tmp"):
                continue  # a temporary file of an interrupted run of ours
            out.add(entry.name)
        return out

    def file(self, name: str) -> Path:
        """The path of an output file, checked to be a plain name inside the folder."""
        if name != safe_name(name) or name in (MANIFEST, ".", ".."):
            raise OutputError(f"{printable(repr(name))} is not a safe output file name")
        path = self.path / name
        if (path.exists() or path.is_symlink()) and name not in self.hashes:
            raise OutputError(
                f"{printable(str(path))}: exists and was not written by brushdesign; not replaced"
            )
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
            raise OutputError(f"{printable(str(path))}: is a folder, expected a file to write")
        try:
            atomic_write_bytes(path, data)
            self._record(name, sha256_bytes(data))
        except OSError as exc:
            raise OutputError(
                f"{printable(str(path))}: cannot write: {exc.strerror or exc}"
            ) from None
        return path

    def write_text(self, name: str, text: str) -> Path:
        """UTF-8 text version of :meth:`write_bytes`."""
        return self.write_bytes(name, text.encode("utf-8"))

    def write_json(self, name: str, obj: object) -> Path:
        """Stable JSON version of :meth:`write_bytes` (see :func:`dumps_json`)."""
        return self.write_text(name, dumps_json(obj))

    def subdir(self, name: str) -> OutputDir:
        """A guarded sub-folder, recorded as the tool's own."""
        path = self.file(name)
        if path.exists() and not path.is_dir():
            raise OutputError(f"{printable(str(path))}: output path exists and is not a folder")
        sub = OutputDir(path, force=self.force)
        try:
            self._record(name, _FOLDER)
        except OSError as exc:
            raise OutputError(
                f"{printable(str(self.path))}: cannot write: {exc.strerror or exc}"
            ) from None
        return sub

    def _record(self, name: str, digest: str) -> None:
        self.hashes[name] = digest
        if name not in self.written:
            self.written.append(name)
        manifest = {
            "tool": "brushdesign",
            "format": MANIFEST_FORMAT,
            "files": dict(sorted(self.hashes.items())),
        }
        atomic_write_text(self.path / MANIFEST, dumps_json(manifest))
