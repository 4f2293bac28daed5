"""The checkpoint of a search in ``--out DIR``: an append-only journal and the counterexample
files, written so that a kill at any moment loses nothing already reported.

Layout::

    DIR/journal.jsonl                      one JSON object per line, each line fsynced
    DIR/counterexamples/<claim>-<key>.json       the minimised instance (exactstreet format)
    DIR/counterexamples/<claim>-<key>.cert.json  its certificate

Journal lines: first ``{"type": "header", "version": 1, "claim", "seed", ...}``, then one
``{"type": "batch", "indices": [...], "results": [...]}`` per evaluated batch (results without
the bulky instance/certificate, which live in the files) and ``{"type": "failed", ...}`` for a
batch given up after a worker died twice.  **Order of writes**: a batch's counterexample files
are written (atomically: temporary file, fsync, rename) *before* its journal line, so every
journal line names files that exist; a kill between the two re-evaluates the batch on
``--resume`` (same seed, same result, the same files rewritten).

Reading: a line that is not JSON or not a journal object is an error naming the file and the
line (:class:`CheckpointError`), except a *last* line without its newline, which is what a kill
in the middle of ``write`` leaves: it is dropped and reported (``truncated``).

A full disk (``ENOSPC``) or any other ``OSError`` while writing becomes :class:`StoreError`
with the path; files already written stay (nothing is deleted).
"""

from __future__ import annotations

import errno
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ExactStreetError, InputError

__all__ = ["CheckpointError", "Disk", "RunStore", "StoreError"]

JOURNAL = "journal.jsonl"
VERSION = 1


class CheckpointError(InputError):
    """An unreadable or inconsistent checkpoint (exit 2): names the file and line."""


class StoreError(ExactStreetError):
    """Writing the checkpoint failed (a full disk, permissions): the run cannot go on."""


class Disk:
    """The two writes a store makes; tests replace it to simulate a full disk."""

    def write_atomic(self, path: Path, text: str) -> None:
        tmp = path.with_name(f".{path.name}.tmp")
        try:
            with open(tmp, "w", encoding="utf-8") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, path)
        except BaseException:
            try:
                os.unlink(tmp)
            except FileNotFoundError:
                pass
            raise

    def append_line(self, path: Path, line: str) -> None:
        with open(path, "a", encoding="utf-8") as fh:
            fh.write(line + "\n")
            fh.flush()
            os.fsync(fh.fileno())


def _walk_params(claim: str, cx: dict[str, Any]) -> dict[str, Any]:
    """The instance file's ``walk`` object: the parameters the claim was decided with (the
    certificate's, which the claim fixes where it must: ``det-ratio-9`` walks the deterministic
    strategy, ``identify-<r>`` the reading ``r``), and the claim."""
    params = cx.get("params") or {}
    cert = cx.get("certificate") or {}
    entries = cert.get("claims") if isinstance(cert, dict) else None
    if entries and isinstance(entries[0], dict) and isinstance(entries[0].get("params"), dict):
        params = entries[0]["params"]
    return {**{k: (str(v) if k in ("unit", "eps") and v is not None else v)
               for k, v in params.items()}, "claim": claim}


def _describe_os_error(exc: OSError, path: Path) -> str:
    if exc.errno == errno.ENOSPC:
        return f"{path}: the disk is full (ENOSPC)"
    return f"{path}: cannot write: {exc.strerror or exc}"


@dataclass
class RunStore:
    """The journal and files of one ``--out`` directory."""

    out: Path
    disk: Disk = field(default_factory=Disk)
    header: dict[str, Any] | None = None
    #: index -> result (as journaled), for every index done
    done: dict[int, dict[str, Any]] = field(default_factory=dict)
    #: canonical key -> (index, file stem) of the counterexample kept for it
    kept: dict[str, tuple[int, str]] = field(default_factory=dict)
    failed: dict[int, str] = field(default_factory=dict)
    #: a note on a dropped truncated last line, if any
    truncated: str | None = None

    @property
    def journal(self) -> Path:
        return self.out / JOURNAL

    @property
    def cx_dir(self) -> Path:
        return self.out / "counterexamples"

    # -- opening -------------------------------------------------------------------------

    def create(self, header: dict[str, Any]) -> None:
        """Start a new run; refuses a directory that already holds one."""
        if self.journal.exists():
            raise InputError(f"{self.journal}: a search already ran here; continue it with "
                             f"--resume or choose another --out", field="--out")
        try:
            self.cx_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(_describe_os_error(exc, self.cx_dir)) from None
        self.header = {"type": "header", "version": VERSION, **header}
        self._append(self.header)

    def load(self) -> None:
        """Read the journal of an earlier run (``--resume``)."""
        path = self.journal
        try:
            raw = path.read_bytes()
        except FileNotFoundError:
            raise CheckpointError(f"{path}: no journal to resume (start without --resume)",
                                  field="--resume") from None
        except OSError as exc:
            raise CheckpointError(f"{path}: cannot read: {exc.strerror or exc}",
                                  field="--resume") from None
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise CheckpointError(f"{path}: not UTF-8 text", field="--resume") from None
        lines = text.split("\n")
        last_complete = text.endswith("\n")
        if not last_complete and lines and lines[-1]:
            self.truncated = (f"{path}: line {len(lines)} was cut short (the run was killed "
                              f"while writing it) and is ignored; its batch runs again")
        body = lines[:-1]  # after the final newline (or the truncated piece)
        for no, line in enumerate(body, start=1):
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as exc:
                raise CheckpointError(f"{path}: line {no} is not JSON ({exc.msg})",
                                      field="--resume") from None
            if not isinstance(obj, dict) or obj.get("type") not in ("header", "batch", "failed"):
                raise CheckpointError(f"{path}: line {no} is not a journal entry",
                                      field="--resume")
            try:
                self._replay(obj, no)
            except (KeyError, TypeError, ValueError) as exc:
                raise CheckpointError(f"{path}: line {no}: malformed {obj.get('type')} entry "
                                      f"({type(exc).__name__}: {exc})", field="--resume") from None
        if self.header is None:
            raise CheckpointError(f"{path}: line 1 is not a search header", field="--resume")
        try:
            self.cx_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise StoreError(_describe_os_error(exc, self.cx_dir)) from None

    def _replay(self, obj: dict[str, Any], no: int) -> None:
        kind = obj["type"]
        if kind == "header":
            if self.header is not None or no != 1:
                raise ValueError("a second header")
            if obj.get("version") != VERSION:
                raise ValueError(f"journal version {obj.get('version')!r}, expected {VERSION}")
            self.header = obj
            return
        if self.header is None:
            raise ValueError("an entry before the header")
        if kind == "failed":
            for i in obj["indices"]:
                self.failed[int(i)] = str(obj["reason"])
            return
        for r in obj["results"]:
            i = int(r["index"])
            self.done[i] = r
            self.failed.pop(i, None)
            key = r.get("key")
            if key is not None and (key not in self.kept or i < self.kept[key][0]):
                self.kept[key] = (i, str(r["file"]))

    # -- writing ---------------------------------------------------------------------------

    def _append(self, obj: dict[str, Any]) -> None:
        try:
            self.disk.append_line(self.journal, json.dumps(obj, sort_keys=True))
        except OSError as exc:
            raise StoreError(_describe_os_error(exc, self.journal)) from None

    def _write(self, path: Path, obj: Any) -> None:
        try:
            self.disk.write_atomic(path, json.dumps(obj, indent=2, sort_keys=True) + "\n")
        except OSError as exc:
            raise StoreError(_describe_os_error(exc, path)) from None

    def record(self, indices: list[int], results: list[dict[str, Any]]) -> list[str]:
        """Write a batch: counterexample files first, then the journal line.  Returns the
        paths of the counterexample files written (new or replacing a duplicate of a larger
        index, so the file kept for a canonical form is the one of the smallest index, in any
        order of arrival)."""
        claim = self.header["claim"] if self.header else "claim"
        written: list[str] = []
        entries = []
        for r in results:
            entry = {k: v for k, v in r.items() if k != "counterexample"}
            cx = r.get("counterexample")
            if cx is not None:
                key = cx["key"]
                stem = f"{claim}-{key[:16]}"
                entry["key"] = key
                entry["file"] = stem
                prev = self.kept.get(key)
                if prev is None or r["index"] < prev[0]:
                    inst = {"name": f"{claim} counterexample (search seed "
                                    f"{self.header.get('seed') if self.header else '?'}, "
                                    f"candidate {r['index']})", **cx["instance"],
                            # the refutation needs its walk parameters (docs/format.md)
                            "walk": _walk_params(claim, cx)}
                    self._write(self.cx_dir / f"{stem}.json", inst)
                    self._write(self.cx_dir / f"{stem}.cert.json", cx["certificate"])
                    self.kept[key] = (r["index"], stem)
                    written.append(str(self.cx_dir / f"{stem}.json"))
                else:
                    entry["duplicate_of"] = prev[0]
            entries.append(entry)
        self._append({"type": "batch", "indices": indices, "results": entries})
        for e in entries:
            self.done[int(e["index"])] = e
            self.failed.pop(int(e["index"]), None)
        return written

    def record_failed(self, indices: list[int], reason: str) -> None:
        self._append({"type": "failed", "indices": indices, "reason": reason})
        for i in indices:
            self.failed[i] = reason
