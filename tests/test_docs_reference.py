"""The docs are reference, not a journal, and link only into the repository.

Checks over the docs (docs/, README.md, the Markdown under bench/), the comments and docstrings of
the code (hindsight/, tests/, bench/, tools/) and the bundled examples (specs/):

- no line names a work session, an issue number or a clock time in UTC (`JOURNAL` below): what is, not
  when or by whom it was done. Reasons go in docs/decisions/, measured tables in bench/results/;
- every relative link in a Markdown file (text or image, outside code) names a file or folder that
  exists inside the repository, and no doc sends its reader to a file outside it (`OUTSIDE`);
- every section a comment or a doc cites by its title is a heading of that doc;
- every decision record (docs/decisions/NNNN-title.md) has its Context, Decision, Consequences and
  figure, and is listed in docs/decisions/README.md.

`NOT_YET_CHECKED` lists the docs other work is rewriting; the integrator empties it once they are done.
"""

from __future__ import annotations

import ast
import functools
import io
import re
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
JOURNAL = re.compile(
    r"session [0-9]|[(]session|issue #?[0-9]+|[0-9]{2}:[0-9]{2}(:[0-9]{2})? UTC", re.IGNORECASE
)
NOT_YET_CHECKED = frozenset(
    {"docs/runtime.md", "docs/studio.md", "docs/ltlmop.md", "docs/campaigns.md", "docs/editors.md"}
)
# the developers' design notes beside the repository, which a user of Hindsight does not have
OUTSIDE = re.compile(r"(?:\.\./)+shared/|\b(?:SLUGS|LTLMOP|STYLE)\.md\b")
CODE_FOLDERS = ("hindsight", "tests", "bench", "tools")
DECISIONS = ROOT / "docs" / "decisions"
RECORD_TITLE = re.compile(r"^# ([0-9]{4})[.:] +(.+?) *$")
RECORD_PARTS = ("Context", "Decision", "Consequences", "The figure")
FENCE = re.compile(r"^ {0,3}(```|~~~)")
INLINE_CODE = re.compile(r"(`+)(?:(?!\1).)+?\1")
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
EXTERNAL = re.compile(r"^(?:[a-z][a-z0-9+.-]*:|#)", re.IGNORECASE)
# a section cited by its title: `docs/solver.md, "Variable order"` in code, `[solver.md](solver.md),
# "Variable order"` in the docs
CODE_CITATION = re.compile(r'(docs/[\w/-]+\.md)[,;:]? *\(?"([A-Z][^"]*)"')
DOCS_CITATION = re.compile(r'\]\(([\w./-]+\.md)\)[,;:]? *\(?"([A-Z][^"]*)"')
HEADING = re.compile(r"^#{1,6} +(.+?) *$")


def _relative(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def markdown_files() -> list[Path]:
    """Return the Markdown files the checks read: docs/ (with docs/decisions/), README.md, bench/."""
    files = [
        ROOT / "README.md",
        *sorted((ROOT / "docs").rglob("*.md")),
        *sorted((ROOT / "bench").rglob("*.md")),
    ]
    return [path for path in files if path.is_file() and _relative(path) not in NOT_YET_CHECKED]


def python_files() -> list[Path]:
    """Return the Python files whose comments and docstrings are read."""
    return sorted(path for folder in CODE_FOLDERS for path in (ROOT / folder).rglob("*.py"))


def example_files() -> list[Path]:
    """Return the bundled missions, maps and scenarios (specs/), whose comments users read as examples."""
    return sorted(path for path in (ROOT / "specs").rglob("*") if path.suffix in {".spec", ".yaml"})


def comment_lines(source: str) -> list[tuple[int, str]]:
    """Return (line, text) for every comment and every line of a module, class or function docstring."""
    found = [
        (token.start[0], token.string)
        for token in tokenize.generate_tokens(io.StringIO(source).readline)
        if token.type == tokenize.COMMENT
    ]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef) and node.body:
            first = node.body[0]
            value = first.value if isinstance(first, ast.Expr) else None
            if isinstance(value, ast.Constant) and isinstance(value.value, str):
                found += [
                    (first.lineno + offset, text) for offset, text in enumerate(value.value.splitlines())
                ]
    return found


@functools.cache
def _source(path: Path) -> str:
    return path.read_text(encoding="utf-8")


@functools.cache
def _comments(path: Path) -> tuple[tuple[int, str], ...]:
    return tuple(comment_lines(_source(path)))


def comments_matching(path: Path, pattern: re.Pattern[str]) -> list[tuple[int, str]]:
    """Return the comment and docstring lines of a Python file that `pattern` finds something in.

    A file whose text has no match anywhere is not parsed: a comment's text is part of the file's.
    """
    if not pattern.search(_source(path)):
        return []
    return [(number, line) for number, line in _comments(path) if pattern.search(line)]


def prose_lines(text: str) -> list[tuple[int, str]]:
    """Return (line, text) for the lines of a Markdown file outside fenced code, inline code removed."""
    lines, fenced = [], False
    for number, line in enumerate(text.splitlines(), 1):
        if FENCE.match(line):
            fenced = not fenced
        elif not fenced:
            lines.append((number, INLINE_CODE.sub("", line)))
    return lines


def journal_hits() -> list[str]:
    """Return `path:line: text` for every journal line in the docs and the code's comments."""
    hits = [
        f"{_relative(path)}:{number}: {line.strip()}"
        for path in markdown_files()
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if JOURNAL.search(line)
    ]
    for path in python_files():
        hits += [
            f"{_relative(path)}:{number}: {line.strip()}" for number, line in comments_matching(path, JOURNAL)
        ]
    for path in example_files():
        hits += [
            f"{_relative(path)}:{number}: {line.strip()}"
            for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1)
            if JOURNAL.search(line)
        ]
    return hits


def broken_links() -> list[str]:
    """Return `path:line: target` for every relative link that leaves the repository or names nothing."""
    broken = []
    for path in markdown_files():
        for number, line in prose_lines(path.read_text(encoding="utf-8")):
            for target in LINK.findall(line):
                if EXTERNAL.match(target):
                    continue
                resolved = (path.parent / target.split("#", 1)[0]).resolve()
                if not resolved.is_relative_to(ROOT) or not resolved.exists():
                    broken.append(f"{_relative(path)}:{number}: {target}")
    return broken


def outside_references() -> list[str]:
    """Return `path:line: text` for every line of a doc that names a file outside the repository."""
    return [
        f"{_relative(path)}:{number}: {line.strip()}"
        for path in markdown_files()
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if OUTSIDE.search(line)
    ]


def headings(path: Path) -> list[str]:
    """Return the headings of a Markdown file, outside fenced code."""
    return [
        found.group(1)
        for _, line in prose_lines(path.read_text(encoding="utf-8"))
        if (found := HEADING.match(line))
    ]


def _cited(path: Path, title: str) -> bool:
    """Whether `path` has a heading that starts with `title` (a title may omit a heading's parenthesis)."""
    return path.is_file() and any(heading.startswith(title) for heading in headings(path))


def missing_sections() -> list[str]:
    """Return `path:line: doc "title"` for each cited title that no heading of the doc starts with."""
    missing = []
    for path in python_files():
        for number, line in comments_matching(path, CODE_CITATION):
            for doc, title in CODE_CITATION.findall(line):
                if doc not in NOT_YET_CHECKED and not _cited(ROOT / doc, title):
                    missing.append(f'{_relative(path)}:{number}: {doc} "{title}"')
    for path in markdown_files():
        for number, line in prose_lines(path.read_text(encoding="utf-8")):
            for doc, title in DOCS_CITATION.findall(line):
                target = (path.parent / doc).resolve()
                if _relative(target) not in NOT_YET_CHECKED and not _cited(target, title):
                    missing.append(f'{_relative(path)}:{number}: {doc} "{title}"')
    return missing


def test_no_journal_lines_in_docs_or_comments() -> None:
    hits = journal_hits()
    assert not hits, "docs describe what is; move the history out:\n" + "\n".join(hits)


def test_every_relative_link_resolves_inside_the_repository() -> None:
    broken = broken_links()
    assert not broken, "links that do not resolve to a file of the repository:\n" + "\n".join(broken)


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        # the journal's words are split here, so that a plain grep over tests/ finds none in this file
        ("x = 1  # measured in sess" + "ion 4\n", [1]),
        ('"""' + "Iss" + "ue 12's campaign." + '"""\n', [1]),
        ('def f() -> None:\n    """Once.\n\n    at 19:40 ' + 'UTC."""\n', [4]),
        ('TEXT = "' + "iss" + "ue 12" + '"  # a string in code is behaviour, not a comment\n', []),
    ],
)
def test_the_comment_reader_finds_comments_and_docstrings_only(source: str, expected: list[int]) -> None:
    assert [number for number, line in comment_lines(source) if JOURNAL.search(line)] == expected


def test_the_link_reader_skips_code_and_external_links(tmp_path: Path) -> None:
    text = "see [a](a.md) and `[b](b.md)`\n```\n[c](c.md)\n```\n[d](https://x.org) [e](#top) ![f](f.png)\n"
    found = [LINK.findall(line) for _, line in prose_lines(text)]
    assert [target for targets in found for target in targets] == ["a.md", "https://x.org", "#top", "f.png"]


def test_every_cited_section_title_is_a_heading() -> None:
    missing = missing_sections()
    assert not missing, "sections cited by a title no heading has:\n" + "\n".join(missing)


def test_no_doc_sends_its_reader_outside_the_repository() -> None:
    found = outside_references()
    assert not found, "say what the doc relies on instead of naming a file outside the repository:\n" + (
        "\n".join(found)
    )


def decision_records() -> list[Path]:
    """Return the decision records, docs/decisions/NNNN-title.md, in number order."""
    return sorted(DECISIONS.glob("[0-9][0-9][0-9][0-9]-*.md"))


def test_every_decision_record_has_its_title_and_four_parts() -> None:
    wrong = []
    for path in decision_records():
        lines = path.read_text(encoding="utf-8").splitlines()
        title = RECORD_TITLE.match(lines[0]) if lines else None
        if title is None or title.group(1) != path.name[:4]:
            wrong.append(f"{_relative(path)}:1: the first line is not '# {path.name[:4]}. Title'")
        found = headings(path)
        wrong += [
            f"{_relative(path)}: no section '{part}'"
            for part in RECORD_PARTS
            if not any(heading.startswith(part) for heading in found)
        ]
    assert not wrong, "\n".join(wrong)


def test_every_decision_record_is_listed_in_the_index() -> None:
    index = DECISIONS / "README.md"
    listed = {
        target for _, line in prose_lines(index.read_text(encoding="utf-8")) for target in LINK.findall(line)
    }
    missing = []
    for path in decision_records():
        if path.name not in listed:
            title = RECORD_TITLE.match(path.read_text(encoding="utf-8").partition("\n")[0])
            missing.append(f"| [{path.name[:4]}]({path.name}) | {title.group(2) if title else '...'} |")
    assert not missing, f"add these rows to {_relative(index)}, in number order:\n" + "\n".join(missing)


def test_the_outside_reader_finds_design_notes_only() -> None:
    assert OUTSIDE.search("(`../shared/design/LTLMOP.md`, sections 1.7)")
    assert OUTSIDE.search("the semantics, see SLUGS.md")
    assert not OUTSIDE.search('slugs\' semantics ([solver.md](solver.md), "Semantics"), shared caches')


def test_the_citation_readers_find_titles() -> None:
    assert CODE_CITATION.findall('# (docs/solver.md, "Start-up"): and docs/cli.md') == [
        ("docs/solver.md", "Start-up")
    ]
    assert DOCS_CITATION.findall('see [automaton.md](automaton.md) ("Symbolic strategies")') == [
        ("automaton.md", "Symbolic strategies")
    ]
