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

Reading (``load``): a line that is not JSON, repeats a key in an object
(:func:`~exactstreet.files.strict_json_loads`), or is not a journal object is an error naming
the file and the line (:class:`CheckpointError`), and so is a candidate recorded twice (two
``batch`` lines, or one line, naming the same index: the loop never writes that, so the journal
was edited or two journals were joined, and which record is right cannot be told).  Two faults
have a repair: ``load`` finds and reports them, ``repair`` (what ``--resume`` calls once the
run's settings match) mends them and says so in ``notes``:

* a *last* line without its newline is what a kill in the middle of ``write`` leaves: the file
  is truncated to its last complete line (``ftruncate``, fsynced; either length is a readable
  journal, so a kill during the repair is harmless) and its batch runs again.  Without the
  repair the tail is ignored in memory and appending is refused, since a record written onto
  the partial line would make the line after it unreadable;
* a counterexample file (``.json`` or ``.cert.json``) named by the journal that is missing or
  not JSON (a repeated key counts as not JSON, the note naming it): a ``{"type": "void",
  "indices": [i], "reason"}`` line withdraws candidate ``i`` (the smallest index of that
  canonical form), so it is not counted and is evaluated again, which writes the same files
  again (the result is a function of the seed and the index).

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
from ..files import DuplicateKeyError, check_output_dir, strict_json_loads, write_atomic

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
        # the shared writer: a unique temporary file, fsynced, renamed, mode 0o666 & ~umask
        write_atomic(path, text)

    def append_line(self, path: Path, line: str) -> None:
        with open(path, "a", encoding="utf-8") as fh:
            fh.write(line + "\n")
            fh.flush()
            os.fsync(fh.fileno())

    def truncate(self, path: Path, size: int) -> None:
        with open(path, "r+b") as fh:
            fh.truncate(size)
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
    #: what ``load`` found and (with ``repair``) repaired, one sentence each
    notes: list[str] = field(default_factory=list)
    #: index -> journal line of its record (for the errors naming both lines of a duplicate)
    _line_of: dict[int, int] = field(default_factory=dict, repr=False)
    #: False while the journal ends in a partial line (appending onto it would corrupt it)
    _appendable: bool = field(default=True, repr=False)
    #: (line, size to keep, bytes to drop) of a partial last line :meth:`repair` drops
    _cut: tuple[int, int, int] | None = field(default=None, repr=False)
    #: (index, why) of kept counterexamples whose files are gone, for :meth:`repair`
    _bad_files: list[tuple[int, str]] = field(default_factory=list, repr=False)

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
        # the run directory one level (its parent must exist: docs/cli.md, output files), then
        # its counterexamples/ in it; never mkdir(parents=True), which grows a mistyped path
        check_output_dir(self.out, "--out", create=True)
        try:
            self.cx_dir.mkdir(exist_ok=True)
        except OSError as exc:
            raise StoreError(_describe_os_error(exc, self.cx_dir)) from None
        self.header = {"type": "header", "version": VERSION, **header}
        self._append(self.header)

    def load(self) -> None:
        """Read the journal of an earlier run and find the faults that have a repair (module
        docstring): they are reported in ``notes`` and mended by :meth:`repair`; ``load``
        itself writes nothing."""
        path = self.journal
        try:
            raw = path.read_bytes()
        except FileNotFoundError:
            raise CheckpointError(f"{path}: no journal to resume (start without --resume)",
                                  field="--resume") from None
        except OSError as exc:
            raise CheckpointError(f"{path}: cannot read: {exc.strerror or exc}",
                                  field="--resume") from None
        complete = raw[:raw.rfind(b"\n") + 1]  # up to the last newline (empty if none)
        try:
            text = complete.decode("utf-8")
        except UnicodeDecodeError:
            raise CheckpointError(f"{path}: not UTF-8 text", field="--resume") from None
        body = text.split("\n")[:-1]
        for no, line in enumerate(body, start=1):
            try:
                obj = strict_json_loads(line)
            except DuplicateKeyError as exc:
                # which of the two values the run meant cannot be told: refused, not guessed
                raise CheckpointError(f"{path}: line {no}: {exc}", field="--resume") from None
            except json.JSONDecodeError as exc:
                raise CheckpointError(f"{path}: line {no} is not JSON ({exc.msg})",
                                      field="--resume") from None
            if not isinstance(obj, dict) or obj.get("type") not in ("header", "batch", "failed",
                                                                     "void"):
                raise CheckpointError(f"{path}: line {no} is not a journal entry",
                                      field="--resume")
            try:
                self._replay(obj, no)
            except CheckpointError:
                raise
            except (KeyError, TypeError, ValueError) as exc:
                raise CheckpointError(f"{path}: line {no}: malformed {obj.get('type')} entry "
                                      f"({type(exc).__name__}: {exc})", field="--resume") from None
        if self.header is None:
            raise CheckpointError(f"{path}: line 1 is not a search header", field="--resume")
        if len(complete) < len(raw):
            self._cut = (len(body) + 1, len(complete), len(raw) - len(complete))
            self._appendable = False
            self.truncated = (f"{path}: line {len(body) + 1} was cut short (the run was killed "
                              f"while writing it) and is ignored; its batch runs again")
        self._bad_files = self._check_files()

    def _check_files(self) -> list[tuple[int, str]]:
        """The kept counterexamples whose two files are not both there as JSON: (index, why)."""
        bad_files = []
        for _key, (i, stem) in sorted(self.kept.items(), key=lambda kv: kv[1][0]):
            bad = []
            for name in (f"{stem}.json", f"{stem}.cert.json"):
                try:
                    strict_json_loads((self.cx_dir / name).read_text(encoding="utf-8"))
                except FileNotFoundError:
                    bad.append(f"{self.cx_dir / name} is missing")
                except DuplicateKeyError as exc:
                    # edited by hand: rewritten like an unreadable one (the result is a
                    # function of seed and index), the note naming the key
                    bad.append(f"{self.cx_dir / name} is not readable JSON ({exc})")
                except (OSError, UnicodeDecodeError, json.JSONDecodeError):
                    bad.append(f"{self.cx_dir / name} is not readable JSON")
            if bad:
                bad_files.append((i, "; ".join(bad)))
        return bad_files

    def repair(self) -> list[str]:
        """Mend what :meth:`load` found (``--resume`` calls it once the run's settings are
        checked): drop a partial last line from the file, withdraw the candidates whose
        counterexample files are gone.  Returns one sentence per repair."""
        notes = []
        if self._cut is not None:
            no, size, dropped = self._cut
            try:
                self.disk.truncate(self.journal, size)
            except OSError as exc:
                raise StoreError(_describe_os_error(exc, self.journal)) from None
            self._cut, self._appendable = None, True
            notes.append(f"{self.journal}: line {no} was cut short (the run was killed while "
                         f"writing it); the partial record ({dropped} bytes) was dropped from "
                         f"the file and its batch runs again")
        try:
            self.cx_dir.mkdir(exist_ok=True)  # the run directory exists: its journal was read
        except OSError as exc:
            raise StoreError(_describe_os_error(exc, self.cx_dir)) from None
        for i, why in self._bad_files:
            line = self._line_of.get(i, "?")
            self._append({"type": "void", "indices": [i], "reason": f"counterexample file: {why}"})
            self._void(i)
            notes.append(f"{why} (candidate {i}, journal line {line}): candidate {i} is no "
                         f"longer counted and is evaluated again, which writes its files again")
        self._bad_files = []
        self.notes += notes
        return notes

    def _void(self, i: int) -> None:
        r = self.done.pop(i)
        self._line_of.pop(i, None)
        key = r.get("key")
        if key is not None and self.kept.get(key, (None,))[0] == i:
            del self.kept[key]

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
        if kind == "void":
            for i in obj["indices"]:
                if int(i) not in self.done:
                    raise ValueError(f"candidate {i} is withdrawn but was not recorded")
                self._void(int(i))
            return
        indices = [int(i) for i in obj["indices"]]
        got = sorted(int(r["index"]) for r in obj["results"])
        if got != sorted(indices):
            raise ValueError(f"the results are for candidates {got}, the line names {indices}")
        for r in obj["results"]:
            i = int(r["index"])
            if got.count(i) > 1:
                raise CheckpointError(f"{self.journal}: line {no} records candidate {i} twice; "
                                      f"the search never writes that, so the journal was "
                                      f"edited: start a new --out", field="--resume")
            if i in self.done:
                raise CheckpointError(
                    f"{self.journal}: line {no} records candidate {i} again (first on line "
                    f"{self._line_of[i]}); the search never writes that, so the journal was "
                    f"edited or two journals were joined: delete one of the two lines (if "
                    f"they are equal) or start a new --out", field="--resume")
            self.done[i] = r
            self._line_of[i] = no
            self.failed.pop(i, None)
            key = r.get("key")
            if key is not None and (key not in self.kept or i < self.kept[key][0]):
                self.kept[key] = (i, str(r["file"]))

    # -- writing ---------------------------------------------------------------------------

    def _append(self, obj: dict[str, Any]) -> None:
        if not self._appendable:
            raise StoreError(f"{self.journal}: ends in a partial line; repair() it (--resume "
                             f"does) before writing to it")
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

    def withdraw(self, indices: list[int], reason: str) -> None:
        """Withdraw done candidates (a ``void`` line), so that they are evaluated again."""
        self._append({"type": "void", "indices": list(indices), "reason": reason})
        for i in indices:
            self._void(i)

    def record_failed(self, indices: list[int], reason: str) -> None:
        self._append({"type": "failed", "indices": indices, "reason": reason})
        for i in indices:
            self.failed[i] = reason
