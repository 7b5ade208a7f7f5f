"""armature.progress: a line on a terminal once a job has run a while, nothing in a pipe."""

import io

from armature import progress


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_a_pipe_gets_nothing():
    assert progress.reporter("figures", io.StringIO()) is None


def test_a_terminal_gets_one_line_rewritten_after_a_while():
    out = Terminal()
    report = progress.reporter("crowd stadium: instances written", out, after=0.0)
    assert report is not None
    for i in range(1, 4):
        report(i, 3)
    assert out.getvalue() == (
        "\rcrowd stadium: instances written: 1/3\rcrowd stadium: instances written: 2/3"
        "\rcrowd stadium: instances written: 3/3\n"
    )


def test_a_quick_job_stays_silent_on_a_terminal():
    out = Terminal()
    report = progress.reporter("parts", out, after=60.0)
    assert report is not None
    for i in range(1, 11):
        report(i, 10)
    assert out.getvalue() == ""
