"""What the README and the docs/ pages show holds: their links and anchors
resolve, and every `make TARGET` and `armature SUBCOMMAND` they show exists.

- Links (Markdown ``[text](target)``, images ``![alt](src)``, reference
  definitions ``[label]: target`` and HTML ``href``/``src``, outside code):
  a relative target must be a file or folder of the repository (an image a
  file); a ``#anchor``, in the same file or in another Markdown file, must be
  one of that file's headings by GitHub's slug rules (lower case; every
  character but letters, digits, ``_``, ``-`` and spaces dropped; spaces to
  hyphens; a repeated slug numbered ``-1``, ``-2``) or an HTML ``id``/``name``.
  A file's two headings of one slug are refused too: GitHub numbers the
  repeat ``-1``, MkDocs ``_1``, so a link to either would break on one of them.
- Commands, in code (fenced blocks and inline code spans): every ``make
  TARGET`` is asked of make itself, ``make -n TARGET`` in the repository (it
  must say what it would do: not "No rule to make target", nor "Nothing to be
  done" for a file make has no rule for), with ``POSE=wave MODEL=robot_arm
  ANIM=pick_and_place`` given so that the usage checks of ``export`` and
  ``animate`` let make go on. ``-n`` runs no recipe but the lines that call
  ``$(MAKE)``: ``export``'s, which would run ``armature plan`` and runs a
  nested ``make -n``; ``ARMATURE=true`` stands in for the kit's command there
  (what make knows of its targets is the same). Every ``armature SUBCOMMAND``
  must be one of ``armature.cli.app.build_parser()``'s subcommands.
- Rendering (docs/ only, the site's pages): GitHub reads a page as
  CommonMark (markdown-it-py here, with tables), the site as Python-Markdown
  (mkdocs.yml's extensions), and the two part ways on some layouts (a list
  item's paragraph indented by 2, a wrapped line that starts with ``- ``, a
  list with no blank line before it). A page must give the same words and the
  same count of headings, list items, tables and their rows, code blocks and
  images in both.

Each problem is reported as ``path:line: what``, the path relative to the
checked folder.
"""

from __future__ import annotations

import argparse
import difflib
import html
import os
import re
import subprocess
import sys
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

MAKE_VALUES = ("POSE=wave", "MODEL=robot_arm", "ANIM=pick_and_place", "ARMATURE=true")
"""Harmless values for the variables that make's usage checks ask for (export, animate), and ``true`` for the
kit's command in the one recipe line ``-n`` runs (export's: it calls $(MAKE))."""

MAKE_ENV = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")}
"""The environment without an outer make's (under `make test`, its flags would reach ours)."""

_FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
_HEADING = re.compile(r"^ {0,3}(#{1,6})[ \t]+(.*?)(?:[ \t]+#+)?[ \t]*$")
_LINK = re.compile(
    r"(!?)\[(?:[^\[\]]|\[[^\[\]]*\])*\]"  # ![alt] or [text] (one level of brackets inside)
    r"\(\s*(<[^>\n]*>|[^\s()]*(?:\([^\s()]*\)[^\s()]*)*)"  # (target: <...>, or balanced parentheses)
    r"(?:\s+(?:\"[^\"]*\"|'[^']*'))?\s*\)"  # an optional "title"
)
_REFERENCE = re.compile(r"^ {0,3}\[[^\]]+\]:\s*(\S+)", re.MULTILINE)
_HTML_ATTR = re.compile(r"<(?:a|img)\b[^>]*?\b(href|src)\s*=\s*[\"']([^\"']*)[\"']", re.IGNORECASE)
_HTML_ID = re.compile(r"<[a-z][^>]*?\b(?:id|name)\s*=\s*[\"']([^\"']+)[\"']", re.IGNORECASE)
_MAKE = re.compile(r"(?:^|(?<=[\s;&|(]))make[ \t]+([^;&|#\n]*)")
_ARMATURE = re.compile(r"(?:^|(?<=[\s;&|(/]))(?<!from )(?<!import )armature[ \t]+(?!import\b)([A-Za-z0-9_][\w-]*)")
_TARGET = re.compile(r"[A-Za-z0-9_][\w./-]*")


@dataclass(frozen=True, order=True)
class Problem:
    """One thing the docs show that does not hold."""

    path: str
    line: int
    message: str

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: {self.message}"


@dataclass(frozen=True)
class Page:
    """A Markdown file split into what a renderer reads as prose and as code.

    ``unfenced`` is the text with every fenced code block blanked, ``prose``
    with every code span blanked too (their newlines kept, so offsets keep
    their line numbers); ``code`` the code pieces, each with the line it
    starts on.
    """

    path: Path
    text: str
    unfenced: str
    prose: str
    code: tuple[tuple[int, str], ...]

    def line_of(self, offset: int) -> int:
        """The 1-based line number of a character offset of ``prose`` (or ``unfenced``: the same offsets)."""
        return self.prose.count("\n", 0, offset) + 1


def read_page(path: Path) -> Page:
    """Read a Markdown file into prose and code (fenced blocks and inline spans)."""
    text = path.read_text(encoding="utf-8")
    lines = text.split("\n")
    code: list[tuple[int, str]] = []
    blanked: list[str] = []
    fence = ""
    for number, line in enumerate(lines, 1):
        match = _FENCE.match(line)
        if fence:
            if (
                match
                and match.group(1)[0] == fence[0]
                and len(match.group(1)) >= len(fence)
                and not line.strip().strip(fence[0])
            ):
                fence = ""
            else:
                code.append((number, line))
            blanked.append("")
        elif match:
            fence = match.group(1)
            blanked.append("")
        else:
            blanked.append(line)
    unfenced = prose = "\n".join(blanked)
    out = []
    last = 0
    for span in re.finditer(r"(`+)(.+?)(?<!`)\1(?!`)", prose, re.DOTALL):
        if "\n\n" in span.group(2) or re.search(r"\n[ \t]*\n", span.group(2)):
            continue  # a code span ends with its paragraph
        out.append(prose[last : span.start()])
        out.append(re.sub(r"[^\n]", " ", span.group(0)))
        code.append((prose.count("\n", 0, span.start()) + 1, span.group(2).replace("\n", " ")))
        last = span.end()
    out.append(prose[last:])
    return Page(path, text, unfenced, "".join(out), tuple(sorted(code)))


def github_slug(heading: str) -> str:
    """GitHub's anchor of a heading's Markdown text (without the leading #s)."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link or image: its text
    text = re.sub(r"<[^>]+>", "", text).replace("`", "")
    text = re.sub(r"(\*+|\b_+|_+\b)(?=\S)|(?<=\S)(\*+|_+\b)", "", text)  # emphasis marks
    return re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")


def headings(page: Page) -> list[tuple[int, str]]:
    """Every ATX heading of a page outside code: (line, its Markdown text)."""
    return [
        (number, match.group(2))
        for number, line in enumerate(page.unfenced.split("\n"), 1)
        if (match := _HEADING.match(line))
    ]


def anchors(page: Page) -> dict[str, int]:
    """Every anchor of a page (GitHub's numbering of repeats) -> the line that makes it."""
    found: dict[str, int] = {}
    seen: dict[str, int] = {}
    for number, heading in headings(page):
        slug = github_slug(heading)
        anchor = slug if slug not in seen else f"{slug}-{seen[slug]}"
        seen[slug] = seen.get(slug, 0) + 1
        found.setdefault(anchor, number)
    for match in _HTML_ID.finditer(page.prose):
        found.setdefault(match.group(1), page.line_of(match.start()))
    return found


def links(page: Page) -> Iterator[tuple[int, str, bool]]:
    """Every link target of a page's prose: (line, target, whether an image)."""
    for match in _LINK.finditer(page.prose):
        yield page.line_of(match.start()), match.group(2).strip("<>"), match.group(1) == "!"
    for match in _REFERENCE.finditer(page.prose):
        yield page.line_of(match.start()), match.group(1).strip("<>"), False
    for match in _HTML_ATTR.finditer(page.prose):
        yield page.line_of(match.start()), match.group(2), match.group(1).lower() == "src"


def check_links(root: Path, files: list[Path]) -> list[Problem]:
    """Every relative link and anchor of ``files`` (below ``root``) resolves; no page repeats a heading's slug."""
    pages: dict[Path, Page] = {}

    def page_of(path: Path) -> Page:
        if path not in pages:
            pages[path] = read_page(path)
        return pages[path]

    problems = []
    root = root.resolve()
    for path in files:
        page = page_of(path.resolve())
        name = str(path.resolve().relative_to(root))
        seen: dict[str, int] = {}
        for number, heading in headings(page):
            slug = github_slug(heading)
            if slug in seen:
                problems.append(
                    Problem(
                        name,
                        number,
                        f"heading {heading!r}: its anchor #{slug} is line "
                        f"{seen[slug]}'s too (GitHub and MkDocs number repeats apart)",
                    )
                )
            seen.setdefault(slug, number)
        for number, target, image in links(page):
            if re.match(r"[a-z][a-z0-9+.-]*:", target, re.IGNORECASE) or target.startswith("//"):
                continue  # a URL (http:, mailto:): not this repository's to check
            what = "image" if image else "link"
            file_part, _, anchor = target.partition("#")
            if target.startswith("/"):
                problems.append(Problem(name, number, f"{what} {target!r}: absolute; links in the docs are relative"))
                continue
            dest = (path.resolve().parent / file_part).resolve() if file_part else path.resolve()
            if not dest.exists():
                problems.append(Problem(name, number, f"{what} {target!r}: {file_part} does not exist"))
                continue
            if image and not dest.is_file():
                problems.append(Problem(name, number, f"image {target!r}: {file_part} is not a file"))
                continue
            if anchor:
                if dest.suffix.lower() != ".md" or not dest.is_file():
                    problems.append(
                        Problem(name, number, f"{what} {target!r}: #{anchor} into a file that is not Markdown")
                    )
                elif anchor not in anchors(page_of(dest)):
                    where = "this file" if dest == path.resolve() else str(dest.relative_to(root))
                    problems.append(Problem(name, number, f"{what} {target!r}: {where} has no heading #{anchor}"))
    return problems


def shown_commands(page: Page) -> Iterator[tuple[int, str, str]]:
    """Every ``make TARGET`` and ``armature SUBCOMMAND`` in a page's code: (line, "make" or "armature", name)."""
    for number, snippet in page.code:
        for match in _MAKE.finditer(snippet):
            for word in match.group(1).split():
                if word.startswith("#"):
                    break
                if "=" in word or word.startswith(("-", "[", "<", "'", '"', "$")) or not _TARGET.fullmatch(word):
                    continue
                yield number, "make", word
        for match in _ARMATURE.finditer(snippet):
            yield number, "armature", match.group(1)


def make_says(target: str, make_dir: Path) -> str | None:
    """None when ``make -n TARGET`` in ``make_dir`` says what it would do; else make's own words."""
    proc = subprocess.run(
        ["make", "-n", "--no-print-directory", target, *MAKE_VALUES],
        cwd=make_dir,
        check=False,
        capture_output=True,
        text=True,
        encoding="utf-8",
        errors="replace",
        stdin=subprocess.DEVNULL,
        timeout=120,
        env=MAKE_ENV,
    )
    if proc.returncode != 0:
        lines = [line for line in proc.stderr.splitlines() if line.strip()]
        return lines[-1] if lines else f"make -n {target} exited {proc.returncode}"
    if re.search(rf"^make: Nothing to be done for '{re.escape(target)}'\.$", proc.stdout, re.MULTILINE):
        return f"make -n {target}: Nothing to be done (a file, not a target with a rule)"
    return None


def subcommands() -> set[str]:
    """The subcommands of ``armature`` (armature.cli.app.build_parser())."""
    from armature.cli.app import build_parser

    parser = build_parser()
    names: set[str] = set()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            names.update(action.choices)
    return names


def check_commands(root: Path, files: list[Path], make_dir: Path) -> list[Problem]:
    """Each ``make TARGET`` shown in ``files`` is a target of make in ``make_dir``; each ``armature X`` a subcommand."""
    root = root.resolve()
    shown: list[tuple[str, int, str, str]] = []
    for path in files:
        name = str(path.resolve().relative_to(root))
        shown.extend((name, number, tool, word) for number, tool, word in shown_commands(read_page(path)))
    targets = sorted({w for _, _, t, w in shown if t == "make"})
    with ThreadPoolExecutor(max_workers=4) as pool:  # a make -n each, side by side
        verdicts = dict(zip(targets, pool.map(lambda target: make_says(target, make_dir), targets)))
    known = subcommands()
    problems = []
    for name, number, tool, word in shown:
        if tool == "make" and verdicts[word] is not None:
            problems.append(Problem(name, number, f"`make {word}`: {verdicts[word]}"))
        elif tool == "armature" and word not in known:
            problems.append(
                Problem(name, number, f"`armature {word}`: not a subcommand of armature ({', '.join(sorted(known))})")
            )
    return sorted(set(problems))


_BLOCKS = ("h1", "h2", "h3", "h4", "h5", "h6", "ul", "ol", "li", "table", "tr", "pre", "img", "blockquote")


def _shape(html_text: str) -> tuple[dict[str, int], list[str]]:
    """The count of each of ``_BLOCKS`` in rendered HTML, and its words."""
    counts = {tag: len(re.findall(rf"<{tag}[\s>/]", html_text)) for tag in _BLOCKS}
    return counts, html.unescape(re.sub(r"<[^>]+>", " ", html_text)).split()


def check_rendering(root: Path, files: list[Path]) -> list[Problem]:
    """Each of ``files`` renders alike as CommonMark (GitHub) and as Python-Markdown (the site)."""
    import markdown
    from markdown_it import MarkdownIt

    commonmark = MarkdownIt("commonmark").enable("table")
    root = root.resolve()
    problems = []
    for path in files:
        text = path.read_text(encoding="utf-8")
        # the site's extensions (mkdocs.yml), the highlighter without Pygments (its spans split the words)
        site = markdown.markdown(
            text,
            extensions=["tables", "attr_list", "pymdownx.highlight", "pymdownx.superfences"],
            extension_configs={"pymdownx.highlight": {"use_pygments": False}},
        )
        (github_counts, github_words), (site_counts, site_words) = _shape(commonmark.render(text)), _shape(site)
        name = str(path.resolve().relative_to(root))
        differ = [
            f"{tag} {github_counts[tag]} on GitHub, {site_counts[tag]} on the site"
            for tag in _BLOCKS
            if github_counts[tag] != site_counts[tag]
        ]
        if differ:
            problems.append(Problem(name, 1, "renders apart: " + "; ".join(differ)))
        if github_words != site_words:
            matcher = difflib.SequenceMatcher(None, github_words, site_words, autojunk=False)
            op = next(op for op in matcher.get_opcodes() if op[0] != "equal")
            words = " ".join(github_words[max(0, op[1] - 6) : op[2] + 6])
            line = (
                next((n for n, l in enumerate(text.split("\n"), 1) if github_words[max(0, op[1] - 1)] in l), 1)
                if github_words
                else 1
            )
            problems.append(
                Problem(
                    name,
                    line,
                    f"renders apart near {words!r}: GitHub has "
                    f"{' '.join(github_words[op[1] : op[2]])!r}, the site "
                    f"{' '.join(site_words[op[3] : op[4]])!r}",
                )
            )
    return problems


def doc_files(root: Path) -> list[Path]:
    """README.md and every Markdown file below docs/."""
    return [root / "README.md", *sorted((root / "docs").rglob("*.md"))]


def check(root: Path, make_dir: Path | None = None) -> list[Problem]:
    """Every problem of README.md and docs/ below ``root``; make is asked in ``make_dir`` (default ``root``)."""
    files = doc_files(root)
    pages = [path for path in files if path.resolve().parent == (root / "docs").resolve()]
    return sorted(
        check_links(root, files) + check_commands(root, files, make_dir or root) + check_rendering(root, pages)
    )


def main(argv: list[str] | None = None) -> int:
    """``python tests/docs_check.py [ROOT]``: print each problem, exit 1 if any."""
    parser = argparse.ArgumentParser(
        description="Check README.md's and docs/'s links, anchors, make targets and armature subcommands."
    )
    parser.add_argument("root", nargs="?", type=Path, default=Path("."), help="the repository (default .)")
    problems = check(parser.parse_args(argv).root)
    for problem in problems:
        print(problem)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
