"""How a run that raises ends, each with its exit code and its one line: a stop signal, even one
that lands inside code which wraps every error it meets (numpy's import turns any failure to
load its C extension, a stop included, into an ImportError), ends as a stop with nothing said;
Ctrl-C as 130; running out of memory or nesting too deep as one line that says so; anything
else as an internal error whose message is cut at 500 characters."""

from __future__ import annotations

import os
import signal

import pytest

import shgen.api
from shgen import cli
from shgen.errors import Stopped


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_stop_wrapped_in_another_error_is_still_a_stop(monkeypatch, capsys, signum: int) -> None:
    def import_that_wraps(*_: object, **__: object) -> None:
        try:
            os.kill(os.getpid(), signum)  # the handler raises Stopped here
        except Stopped as stop:
            raise ImportError("Error importing numpy: you should not try to import numpy from its source") from stop

    monkeypatch.setattr(shgen.api, "import_coefficients", import_that_wraps)
    code = cli.main(["import", "three.json", "--profile", "three", "-o", "x.json"])
    assert code == 128 + signum
    assert capsys.readouterr().err == ""


def test_an_error_without_a_stop_is_still_an_internal_error(monkeypatch, capsys) -> None:
    def failing(*_: object, **__: object) -> None:
        raise ImportError("no such module")

    monkeypatch.setattr(shgen.api, "import_coefficients", failing)
    assert cli.main(["import", "three.json", "--profile", "three", "-o", "x.json"]) == 2
    assert capsys.readouterr().err == (
        "shgen: error: internal error (ImportError: no such module); run again with --debug for the traceback\n"
    )


def _raising(monkeypatch, error: BaseException) -> None:
    def command(*_: object, **__: object) -> None:
        raise error

    monkeypatch.setattr(shgen.api, "import_coefficients", command)


@pytest.mark.parametrize(
    ("error", "code", "said"),
    [
        (KeyboardInterrupt(), 130, ""),
        (
            MemoryError(),
            2,
            "shgen: error: out of memory (a smaller image, a lower --order or --max-pixels help)\n",
        ),
        (RecursionError(), 2, "shgen: error: the input is nested too deeply to read\n"),
        (
            ValueError("word " * 200),
            2,
            f"shgen: error: internal error ({('ValueError: ' + 'word ' * 200)[:500]}); run again with --debug for"
            " the traceback\n",
        ),
    ],
    ids=["interrupt", "memory", "recursion", "long"],
)
def test_each_failure_ends_with_its_code_and_line(
    monkeypatch, capsys, error: BaseException, code: int, said: str
) -> None:
    _raising(monkeypatch, error)
    assert cli.main(["import", "three.json", "--profile", "three", "-o", "x.json"]) == code
    assert capsys.readouterr().err == said


def test_a_stop_while_a_failure_is_said_is_a_stop(monkeypatch, capsys) -> None:
    """A signal that lands while main() is saying an error ends the run as that stop, with no
    traceback, and with the code of the first stop where one came before."""
    from shgen import diagnostics

    _raising(monkeypatch, shgen.errors.ShgenError("a refusal"))

    def interrupted() -> None:
        os.kill(os.getpid(), signal.SIGTERM)

    monkeypatch.setattr(diagnostics, "discard", interrupted)
    assert cli.main(["import", "three.json", "--profile", "three", "-o", "x.json"]) == 128 + signal.SIGTERM
    assert capsys.readouterr().err == ""
