"""Atomic files: nothing half-written is ever left on disk (a temporary file in the same
directory, renamed over the target only once complete, removed on any failure).

Based on: POSIX ``rename`` atomicity (``os.replace``), the project rule that an interrupted run
leaves no partial output.  One implementation for the CLI, the certificates and the plots.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path

__all__ = ["write_atomic"]


def write_atomic(path: str | os.PathLike[str],
                 data: str | bytes | Callable[[], Iterable[str]]) -> None:
    """Write ``data`` (text, bytes, or a callable yielding text chunks) to ``path`` atomically."""
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp",
                               dir=target.parent if str(target.parent) else ".")
    try:
        if isinstance(data, bytes):
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
        else:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                if isinstance(data, str):
                    fh.write(data)
                else:
                    for chunk in data():
                        fh.write(chunk)
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
