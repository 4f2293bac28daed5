"""Files in and out: atomic writes, the rule for output paths, and strict JSON reading.

Atomic files: nothing half-written is ever left on disk (a temporary file in the same
directory, renamed over the target only once complete, removed on any failure).  Based on:
POSIX ``rename`` atomicity (``os.replace``), the project rule that an interrupted run leaves no
partial output.  One implementation for the CLI, the certificates and the plots.

Permissions: a written file gets the mode a plain ``open(path, "w")`` would give it,
``0o666 & ~umask`` (the temporary file of :func:`tempfile.mkstemp` is ``0o600``, which would
otherwise stay on the result whatever the user's umask).

Output paths (:func:`check_output_path`; ``docs/cli.md``): the parent directory of an output
must exist; exactstreet creates no directory except its own output directory
(:data:`DEFAULT_OUTPUT_DIR`, one level, in an existing directory), so a mistyped path is refused
instead of growing a tree.  An output *directory* (``search --out``, :func:`check_output_dir`)
is created itself, one level; its parent must exist.

Strict JSON (:func:`strict_json_loads`): an object with a repeated key is refused (Python's
``json`` keeps the last value silently, so ``"s": 0 ... "s": 1`` would mean ``s = 1`` with no
word), naming the key and where it is.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from .errors import InputError

__all__ = ["DEFAULT_OUTPUT_DIR", "DuplicateKeyError", "check_output_dir", "check_output_path",
           "current_umask", "strict_json_loads", "write_atomic"]

#: The one directory exactstreet creates when missing: where ``certify`` writes by default.
DEFAULT_OUTPUT_DIR = "exactstreet-out"


def current_umask() -> int:
    """The process's umask, read without changing it where the system allows."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)  # the portable way: set and restore at once
    os.umask(mask)
    return mask


def _sync(fh: Any) -> None:
    # on disk before the rename: after a crash the target is the old file or the new one,
    # never an empty one (a rename can reach the disk before the data it names)
    fh.flush()
    os.fsync(fh.fileno())


def write_atomic(path: str | os.PathLike[str],
                 data: str | bytes | Callable[[], Iterable[str]]) -> None:
    """Write ``data`` (text, bytes, or a callable yielding text chunks) to ``path`` atomically,
    with mode ``0o666 & ~umask``."""
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp",
                               dir=target.parent if str(target.parent) else ".")
    try:
        os.fchmod(fd, 0o666 & ~current_umask())
        if isinstance(data, bytes):
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
                _sync(fh)
        else:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                if isinstance(data, str):
                    fh.write(data)
                else:
                    for chunk in data():
                        fh.write(chunk)
                _sync(fh)
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def check_output_path(path: str | os.PathLike[str], option: str, *,
                      create: bool = False) -> Path:
    """Check that ``path`` can be an output file of option ``option`` (``docs/cli.md``).

    Refused with an :class:`InputError` (exit 2) naming the option: a path that is a directory,
    and a path whose parent directory does not exist (or is not a directory) -- unless that
    parent is named :data:`DEFAULT_OUTPUT_DIR` and lies in an existing directory: exactstreet's
    own output directory, which ``create=True`` makes (one level; callers check first without
    ``create``, before any work, and create just before writing).
    """
    target = Path(path)
    parent = target.parent
    if target.is_dir():
        raise InputError(f"{option} {target}: is a directory", field=option)
    if not parent.exists() and parent.name == DEFAULT_OUTPUT_DIR and parent.parent.is_dir():
        if create:
            try:
                parent.mkdir(exist_ok=True)
            except OSError as exc:
                raise InputError(f"{option} {target}: cannot create the directory {parent}: "
                                 f"{exc.strerror or exc}", field=option) from None
        return target
    if not parent.exists():
        raise InputError(f"{option} {target}: the directory {parent} does not exist "
                         "(exactstreet creates no directory but its own "
                         f"{DEFAULT_OUTPUT_DIR}/; create it first)", field=option)
    if not parent.is_dir():
        raise InputError(f"{option} {target}: {parent} is not a directory", field=option)
    return target


def check_output_dir(path: str | os.PathLike[str], option: str, *,
                     create: bool = False) -> Path:
    """Check that ``path`` can be an output *directory* of option ``option`` (``search
    --out``; ``docs/cli.md``): the directory itself is the output, so it may be missing and is
    then created -- one level, never its parents -- but its parent must exist.

    Refused with an :class:`InputError` (exit 2) naming the option: a path that exists and is
    not a directory, a parent that does not exist or is not a directory.  ``create=True`` makes
    the directory (callers check first without it, before any work).
    """
    target = Path(path)
    parent = target.parent
    if target.exists() and not target.is_dir():
        raise InputError(f"{option} {target}: is not a directory", field=option)
    if not target.exists():
        if not parent.exists():
            raise InputError(f"{option} {target}: the directory {parent} does not exist "
                             "(exactstreet creates the run directory itself, one level, "
                             "never its parents; create it first)", field=option)
        if not parent.is_dir():
            raise InputError(f"{option} {target}: {parent} is not a directory", field=option)
        if create:
            try:
                target.mkdir(exist_ok=True)  # one level: a missing parent is an error
            except OSError as exc:
                raise InputError(f"{option} {target}: cannot create the directory: "
                                 f"{exc.strerror or exc}", field=option) from None
    return target


class DuplicateKeyError(ValueError):
    """A JSON object names one key twice (the message names the key and the object).

    ``key`` is the repeated key, ``field`` its path (``features[0].properties.s``)."""

    def __init__(self, message: str, key: str, field: str) -> None:
        super().__init__(message)
        self.key, self.field = key, field


def _where(path: list[str]) -> str:
    return "".join(path) or "the top-level object"


def strict_json_loads(text: str, **hooks: Any) -> Any:
    """``json.loads(text, **hooks)``, refusing any object that repeats a key.

    The error (:class:`DuplicateKeyError`, a ``ValueError``) names the key and the object it is
    in, as a path such as ``features[0].properties``: ``json`` builds objects from the inside
    out, so each object is tagged with its keys and the path is found after the parse.
    """
    found: list[tuple[str, dict[str, Any]]] = []

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in items:
            if key in out:
                found.append((key, out))
            out[key] = value
        return out

    data = json.loads(text, object_pairs_hook=pairs, **hooks)
    if found:
        key, obj = found[0]
        where = _locate(data, obj, []) or []
        field = "".join([*where, f".{key}" if where else key])
        raise DuplicateKeyError(f"{field}: the key {key!r} appears twice in "
                                f"{_where(where)} (JSON readers disagree on which one wins; "
                                "give it once)", key, field)
    return data


def _locate(node: Any, target: dict[str, Any], path: list[str]) -> list[str] | None:
    if node is target:
        return path
    if isinstance(node, dict):
        for k, v in node.items():
            sub = f".{k}" if path else str(k)
            got = _locate(v, target, [*path, sub])
            if got is not None:
                return got
    elif isinstance(node, list):
        for i, v in enumerate(node):
            got = _locate(v, target, [*path, f"[{i}]"])
            if got is not None:
                return got
    return None
