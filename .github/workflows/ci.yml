# The README's `make test` on a stock Ubuntu runner, with Ubuntu's own OpenSCAD.
# `make setup` installs the Debian packages with apt-get only as root, so the
# runner installs them first (`sudo make system`, the root part of setup) and
# runs the suite as its own user, as a person would. The suite writes
# reports/junit.xml, and reports/<model>-<pose>/ for a failing comparison;
# reports/ is uploaded when the job fails. The comparison table goes to the
# job's summary page (GITHUB_STEP_SUMMARY).
name: ci

on:
  push:
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

jobs:
  test:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4

      - name: Cache the virtualenv
        uses: actions/cache@v4
        with:
          path: .venv
          key: venv-${{ runner.os }}-${{ hashFiles('pyproject.toml') }}

      - name: Install OpenSCAD, Xvfb, admesh, PrusaSlicer (apt-get, as root)
        run: sudo make system

      - name: make test
        run: make test

      - name: Upload the reports of the failing comparisons
        if: failure()
        uses: actions/upload-artifact@v4
        with:
          name: reports
          path: reports/
          if-no-files-found: ignore
