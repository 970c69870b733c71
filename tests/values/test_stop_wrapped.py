"""A stop signal that lands inside code which wraps every error it meets (numpy's import turns
any failure to load its C extension, a stop included, into an ImportError) still ends the run as
a stop: the stop's exit code and nothing said, not an internal error."""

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
