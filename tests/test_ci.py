""".github/workflows/ci.yml: actionlint passes on it, and its steps are the README's commands.

actionlint is the real binary (rhysd/actionlint, which ``make setup`` builds
into the virtualenv); a broken copy of the workflow shows that it can fail.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT

WORKFLOW = ROOT / ".github" / "workflows" / "ci.yml"
ACTIONLINT = Path(sys.executable).parent / "actionlint"


def actionlint(path: Path) -> subprocess.CompletedProcess:
    assert ACTIONLINT.is_file(), f"{ACTIONLINT} is missing: `make setup` installs it"
    return subprocess.run(
        [str(ACTIONLINT), "-no-color", str(path)], capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=120
    )


def test_actionlint_passes_on_the_workflow():
    proc = actionlint(WORKFLOW)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.parametrize(
    "old, new, complaint",
    [
        ("if: failure()", "if: failed()", "undefined function"),  # not an Actions function
        ("runs-on: ubuntu-latest", "runs_on: ubuntu-latest", "unexpected key"),  # a misspelt key
        ("hashFiles('pyproject.toml')", "hashFiles('pyproject.toml'", "unexpected end of input"),  # a broken expression
    ],
)
def test_actionlint_fails_a_broken_copy(tmp_path, old, new, complaint):
    text = WORKFLOW.read_text(encoding="utf-8")
    assert text.count(old) == 1, f"{WORKFLOW} no longer has {old!r}"
    broken = tmp_path / ".github" / "workflows" / "ci.yml"
    broken.parent.mkdir(parents=True)
    broken.write_text(text.replace(old, new))
    proc = actionlint(broken)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert complaint in proc.stdout.lower(), proc.stdout


def test_the_workflow_runs_the_readmes_commands():
    """`sudo make system` then `make test`, as the README says; the virtualenv
    cached on pyproject.toml; reports/ uploaded when the job fails."""
    text = WORKFLOW.read_text(encoding="utf-8")
    runs = re.findall(r"^\s+run: (.+)$", text, re.M)
    assert runs == ["sudo make system", "make test"]
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for command in runs:
        assert re.search(rf"^{re.escape(command)}(\s|$)", readme, re.M), f"the README does not show `{command}`"
    assert re.search(
        r"uses: actions/cache@v\d+\n\s+with:\n\s+path: \.venv\n\s+key: .*hashFiles\('pyproject\.toml'\)", text
    )
    assert re.search(
        r"if: failure\(\)\n\s+uses: actions/upload-artifact@v\d+\n\s+with:\n\s+name: reports\n"
        r"\s+path: reports/",
        text,
    )
    assert "runs-on: ubuntu-latest" in text
