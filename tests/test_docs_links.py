"""The documentation stands alone: every reference in it resolves inside this repository.

Checked, on the Markdown of ``README.md``, ``docs/`` and ``proofs/`` and on the text (docstrings,
comments, help strings) of the package:

* every relative Markdown link ``[text](target)`` names an existing file or folder, and its
  ``#anchor``, if any, is the GitHub slug of a heading of the target page;
* every ``docs/....md`` (or ``proofs/....md``) path mentioned in the text exists, and a section it
  cites (``docs/design.md §2.7``, ``section 3``) is a numbered heading of that page;
* nothing cites the design notes that live outside the repository (users do not have them).
"""

from __future__ import annotations

import re
import unicodedata
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: Markdown whose links are checked.
MARKDOWN = sorted([ROOT / "README.md", *(ROOT / "docs").rglob("*.md"),
                   *(ROOT / "proofs").rglob("*.md")])
#: Python whose mentions of documentation pages are checked (links are Markdown only).
PYTHON = sorted([*(ROOT / "exactstreet").rglob("*.py"), *(ROOT / "tests").rglob("*.py")])

# Spelled in two pieces so that this file does not cite what it forbids.
_OUTSIDE = re.compile("DESIGN" + r"\.md|\.\./" + "shared")
_LINK = re.compile(r"(?<!!)\[(?:[^\]\\]|\\.)*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
_IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")
_PAGE = re.compile(r"\b((?:docs|proofs)/[A-Za-z0-9_./-]+\.md)\b")
_PAGE_SECTION = re.compile(
    r"\b((?:docs|proofs)/[A-Za-z0-9_./-]+\.md)`?(?:'s)?,? (?:§|sections? )(\d+(?:\.\d+)?)")
_FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)


def _slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, markup and punctuation dropped, spaces to '-'."""
    text = re.sub(r"`|\*\*|__", "", heading.strip()).lower()
    out = []
    for ch in text:
        if ch in " -_" or unicodedata.category(ch)[0] in "LN":
            out.append("-" if ch == " " else ch)
    return "".join(out)


@cache
def _headings(page: Path) -> tuple[frozenset[str], frozenset[str]]:
    """(anchors, section numbers) of a Markdown page; repeated headings get GitHub's ``-1``."""
    text = _FENCE.sub("", page.read_text(encoding="utf-8"))
    anchors: set[str] = set()
    numbers: set[str] = set()
    seen: dict[str, int] = {}
    for m in re.finditer(r"^#{1,6}\s+(.+?)\s*#*\s*$", text, re.M):
        base = _slug(m.group(1))
        k = seen.get(base, 0)
        seen[base] = k + 1
        anchors.add(base if k == 0 else f"{base}-{k}")
        num = re.match(r"(\d+(?:\.\d+)*)\.?\s", m.group(1))
        if num:
            numbers.add(num.group(1))
    return frozenset(anchors), frozenset(numbers)


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else str(path)


def _link_problems(page: Path) -> list[str]:
    text = _FENCE.sub("", page.read_text(encoding="utf-8"))
    problems = []
    for m in [*_LINK.finditer(text), *_IMAGE.finditer(text)]:
        target = m.group(1).strip("<>")
        if re.match(r"[a-z][a-z0-9+.-]*:", target):  # http:, mailto: ...: not ours to check
            continue
        file_part, _, anchor = target.partition("#")
        dest = page if not file_part else (page.parent / file_part).resolve()
        line = text.count("\n", 0, m.start()) + 1
        where = f"{_rel(page)}:{line}: link {target!r}"
        if not dest.exists():
            problems.append(f"{where}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in _headings(dest)[0]:
            problems.append(f"{where}: no heading with anchor #{anchor} in {_rel(dest)}")
    return problems


def _mention_problems(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8")
    problems = []
    for m in _PAGE.finditer(text):
        if not (ROOT / m.group(1)).is_file():
            line = text.count("\n", 0, m.start()) + 1
            problems.append(f"{_rel(path)}:{line}: {m.group(1)} does not exist")
    for m in _PAGE_SECTION.finditer(text):
        page = ROOT / m.group(1)
        if page.is_file() and m.group(2) not in _headings(page)[1]:
            line = text.count("\n", 0, m.start()) + 1
            problems.append(f"{_rel(path)}:{line}: {m.group(1)} has no section {m.group(2)}")
    return problems


@pytest.mark.parametrize("page", MARKDOWN, ids=_rel)
def test_markdown_links_resolve(page: Path) -> None:
    assert _link_problems(page) == []


@pytest.mark.parametrize("path", [p for p in MARKDOWN + PYTHON if p != Path(__file__).resolve()],
                         ids=_rel)
def test_mentioned_pages_and_sections_exist(path: Path) -> None:
    assert _mention_problems(path) == []


def test_nothing_cites_notes_outside_the_repository() -> None:
    this = Path(__file__).resolve()
    found = [f"{_rel(p)}:{n}" for p in MARKDOWN + PYTHON if p != this
             for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
             if _OUTSIDE.search(line)]
    assert found == []


def test_slug_follows_github() -> None:
    assert _slug("5. Visibility and the gap sensor (`exactstreet.visibility`, `x.gaps`)") == \
        "5-visibility-and-the-gap-sensor-exactstreetvisibility-xgaps"
    assert _slug("`exactstreet certify` and the HTML report") == \
        "exactstreet-certify-and-the-html-report"
    assert _slug("2.4 Critical lines") == "24-critical-lines"


def test_the_checks_catch_a_planted_break(tmp_path: Path) -> None:
    """A broken link, a bad anchor, a missing page and a missing section are each reported."""
    page = tmp_path / "p.md"
    page.write_text("# Title\n\n## 1. One\n\n[a](missing.md) [b](#nowhere) [c](#1-one) [d](p.md)\n"
                    "```\n[in a fence](ignored.md)\n```\n", encoding="utf-8")
    problems = _link_problems(page)
    assert len(problems) == 2 and "missing.md" in problems[0] and "#nowhere" in problems[1]
    py = tmp_path / "m.py"
    py.write_text('"""See docs/nowhere.md and docs/design.md §9.9 and docs/design.md §2.7."""\n',
                  encoding="utf-8")
    problems = _mention_problems(py)
    assert len(problems) == 2 and "nowhere.md" in problems[0] and "9.9" in problems[1]
