"""The README and the docs/ site: every link, anchor, image, make target and
armature subcommand they show exists (tests/docs_check.py), and the site's
strict build (make docs) fails on a broken link or anchor."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

import docs_check

from conftest import ROOT


def test_the_readme_is_short():
    lines = (ROOT / "README.md").read_text(encoding="utf-8").count("\n")
    assert lines <= 200, f"README.md has {lines} lines; at most 200 (the rest goes into docs/)"


def test_the_readme_and_docs_hold():
    """README.md's and docs/'s links, anchors and images resolve; their make targets and subcommands exist."""
    problems = docs_check.check(ROOT)
    assert not problems, "\n".join(map(str, problems))


def _copy_docs(tmp_path: Path) -> Path:
    root = tmp_path / "repo"
    root.mkdir()
    shutil.copy2(ROOT / "README.md", root / "README.md")
    shutil.copytree(ROOT / "docs", root / "docs")
    shutil.copy2(ROOT / "mkdocs.yml", root / "mkdocs.yml")
    (root / "tools").mkdir()
    shutil.copy2(ROOT / "tools" / "mkdocs_live.py", root / "tools" / "mkdocs_live.py")  # mkdocs.yml's hook
    return root


def _break(path: Path, old: str, new: str) -> int:
    """Replace the first ``old`` in ``path`` by ``new``; the line it is on."""
    text = path.read_text(encoding="utf-8")
    assert old in text, f"{path} no longer has {old!r}: pick another to break"
    at = text.index(old)
    path.write_text(text[:at] + new + text[at + len(old) :], encoding="utf-8")
    return text.count("\n", 0, at) + 1


def test_the_checker_reports_each_broken_thing_with_its_file_and_line(tmp_path):
    root = _copy_docs(tmp_path)
    readme, make_md = root / "README.md", root / "docs" / "make.md"
    expected = {
        (
            "README.md",
            _break(readme, "(docs/gui.md)", "(docs/gui-missing.md)"),
            "link 'docs/gui-missing.md': docs/gui-missing.md does not exist",
        ),
        (
            "README.md",
            _break(readme, "(docs/make.md#the-ci)", "(docs/make.md#the-cd)"),
            "link 'docs/make.md#the-cd': docs/make.md has no heading #the-cd",
        ),
        (
            "README.md",
            _break(readme, "docs/pictures/humanoid-sit.png", "docs/pictures/humanoid-sat.png"),
            "image 'docs/pictures/humanoid-sat.png': docs/pictures/humanoid-sat.png does not exist",
        ),
        (
            "README.md",
            _break(readme, "[Engines and speed](docs/engines.md)", "[Two commands](#two-commandz)"),
            "link '#two-commandz': this file has no heading #two-commandz",
        ),
        (
            "README.md",
            _break(
                readme, "armature export humanoid wave --format step", "armature exprot humanoid wave --format step"
            ),
            "`armature exprot`: not a subcommand of armature",
        ),
        (
            "docs/make.md",
            _break(make_md, "`make docs` builds", "`make dcos` builds"),
            "`make dcos`: make: *** No rule to make target 'dcos'.  Stop.",
        ),
        (
            "docs/make.md",
            _break(make_md, "## make pictures, make bench\n", "## make clean\n"),
            "heading 'make clean': its anchor #make-clean is line ",
        ),
        (
            "docs/index.md",
            _break(root / "docs" / "index.md", "(comparison.md)", "(comparison.md#the-figures)"),
            "link 'comparison.md#the-figures': docs/comparison.md has no heading #the-figures",
        ),
    }
    problems = docs_check.check(root, make_dir=ROOT)
    found = {(p.path, p.line) for p in problems}
    assert found == {(path, line) for path, line, _ in expected}, "\n".join(map(str, problems))
    for path, line, words in expected:
        (problem,) = [p for p in problems if (p.path, p.line) == (path, line)]
        assert problem.message.startswith(words), str(problem)


def test_the_checker_sees_a_page_that_github_and_the_site_render_apart(tmp_path):
    """A wrapped line starting with "- " inside a list item: a nested list on GitHub, text on the site."""
    root = _copy_docs(tmp_path)
    page = root / "docs" / "models.md"
    _break(page, "`arms = 170 sin(clamp(phase - 20 column", "`arms = 170 sin(clamp(phase\n  - 20 column")
    assert not docs_check.check_rendering(ROOT, [ROOT / "docs" / "models.md"])
    problems = docs_check.check_rendering(root, [page])
    assert problems and all(p.path == "docs/models.md" and p.message.startswith("renders apart") for p in problems)
    assert "ul 2 on GitHub, 1 on the site" in problems[0].message, problems


def test_make_n_is_what_judges_a_target():
    """A file make has no rule for is no target; a phony target with a rule is (docs/ is also a folder)."""
    assert (
        docs_check.make_says("README.md", ROOT) == "make -n README.md: Nothing to be done (a file, not a target "
        "with a rule)"
    )
    assert docs_check.make_says("docs", ROOT) is None
    assert docs_check.make_says("export", ROOT) is None


def test_the_anchors_are_the_sites_too():
    """GitHub's slugs (the checker's) are the site's (mkdocs.yml: pymdownx.slugs), for every heading shown."""
    from pymdownx.slugs import slugify

    site = slugify(case="lower")
    for path in docs_check.doc_files(ROOT):
        for line, heading in docs_check.headings(docs_check.read_page(path)):
            assert docs_check.github_slug(heading) == site(heading, "-"), f"{path}:{line}: {heading!r}"


def test_make_test_builds_the_site_strictly_before_pytest():
    proc = subprocess.run(
        ["make", "-n", "--no-print-directory", "test"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=docs_check.MAKE_ENV,
        stdin=subprocess.DEVNULL,
        timeout=60,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert "mkdocs build --strict " in proc.stdout, proc.stdout
    assert "--quiet" not in proc.stdout.split("mkdocs build", 1)[1].split("\n", 1)[0], "--quiet would pass warnings"
    assert proc.stdout.index("mkdocs build --strict ") < proc.stdout.index("pytest.main"), proc.stdout


@pytest.mark.skipif(
    not (ROOT / ".venv" / "bin" / "mkdocs").exists(),
    reason="mkdocs is not installed (make setup installs the test extras)",
)
def test_make_docs_fails_on_a_broken_link_and_a_broken_anchor(tmp_path):
    """make docs itself (make test's first step), on a copy with one broken link and one broken anchor:
    mkdocs.yml's validation and --strict (not silenced by --quiet, which would pass them) fail it."""
    root = _copy_docs(tmp_path)
    shutil.copy2(ROOT / "Makefile", root / "Makefile")
    _break(root / "docs" / "gui.md", "\n", "\n\nSee [the nothing](nothing.md).\n")
    _break(root / "docs" / "models.md", "engines.md#speed-the-crowd-at-every-size", "engines.md#speed-of-light")
    venv = ROOT / ".venv"  # the kit's virtualenv, never remade (-o: its stamp counts as done)
    proc = subprocess.run(
        ["make", "--no-print-directory", "-o", f"{venv}/.installed", "docs", f"VENV={venv}"],
        cwd=root,
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
        timeout=120,
        env=docs_check.MAKE_ENV,
        check=False,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Doc file 'gui.md' contains a link 'nothing.md', but the target is not found" in proc.stderr, proc.stderr
    assert (
        "Doc file 'models.md' contains a link 'engines.md#speed-of-light', but the doc 'engines.md' does not "
        "contain an anchor '#speed-of-light'"
    ) in proc.stderr, proc.stderr
    assert "Aborted with 2 warnings in strict mode" in proc.stderr, proc.stderr
    assert not (root / "site").exists(), "make docs builds into a temporary folder"
