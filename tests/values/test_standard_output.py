"""Standard output that cannot take a command's text, in process (tests/test_security.py runs the
same as processes on a closed descriptor and on /dev/full): one line on stderr naming the
system's own reason, exit code 2, and the caller's sys.stdout given back."""

from __future__ import annotations

import errno
import io
import os
import sys
from pathlib import Path

import pytest

from shgen.cli import main

ROOT = Path(__file__).resolve().parents[2]
COMMAND = ["tradeoff", str(ROOT / "tests" / "data" / "handmade.json"), "--orders", "1"]


class _Refusing(io.StringIO):
    """A stream whose write or flush fails as a full disk or a closed file does."""

    def __init__(self, failing: str, error: Exception) -> None:
        super().__init__()
        self.failing, self.error = failing, error

    def write(self, text: str) -> int:
        if self.failing == "write":
            raise self.error
        return super().write(text)

    def flush(self) -> None:
        if self.failing == "flush":
            raise self.error


def _run(stdout: object, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> tuple[int, str]:
    capsys.readouterr()
    monkeypatch.setattr(sys, "stdout", stdout)
    code = main(COMMAND)
    assert sys.stdout is stdout  # given back as it was
    monkeypatch.undo()
    return code, capsys.readouterr().err


@pytest.mark.parametrize(
    ("failing", "error", "reason"),
    [
        ("write", OSError(errno.ENOSPC, os.strerror(errno.ENOSPC)), os.strerror(errno.ENOSPC)),
        ("flush", OSError(errno.ENOSPC, os.strerror(errno.ENOSPC)), os.strerror(errno.ENOSPC)),
        ("write", OSError(errno.EPIPE, os.strerror(errno.EPIPE)), os.strerror(errno.EPIPE)),
        ("write", ValueError("I/O operation on closed file."), "I/O operation on closed file."),
        ("flush", ValueError("I/O operation on closed file."), "I/O operation on closed file."),
    ],
)
def test_an_unwritable_stream_is_one_line_with_its_reason(
    failing: str, error: Exception, reason: str, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    code, err = _run(_Refusing(failing, error), capsys, monkeypatch)
    assert code == 2
    assert err == f"shgen: error: cannot write to standard output: {reason}\n"


def test_no_standard_output_at_all_is_a_bad_descriptor(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    code, err = _run(None, capsys, monkeypatch)
    assert code == 2
    assert err == f"shgen: error: cannot write to standard output: {os.strerror(errno.EBADF)}\n"


def test_a_writable_stream_gets_the_whole_report(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    stream = _Refusing("neither", OSError())
    code, err = _run(stream, capsys, monkeypatch)
    assert (code, err) == (0, "")
    report = stream.getvalue()
    assert report.endswith("\n") and "order" in report.lower()


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.mark.parametrize(("stream", "terminal"), [(_Terminal("already here"), True), (io.StringIO("so far"), False)])
def test_the_guard_answers_for_the_stream_it_wraps(
    stream: io.StringIO, terminal: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    from shgen import cli

    seen: list[tuple[bool, str]] = []

    def probe(arguments: object) -> int:
        seen.append((sys.stdout.isatty(), sys.stdout.getvalue()))  # type: ignore[attr-defined]
        return 0

    monkeypatch.setattr(
        cli, "COMMANDS", tuple(c._replace(run=probe) if c.name == "tradeoff" else c for c in cli.COMMANDS)
    )
    monkeypatch.setattr(sys, "stdout", stream)
    assert main(COMMAND) == 0
    monkeypatch.undo()
    assert seen == [(terminal, stream.getvalue())]


def test_no_stream_is_no_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    from shgen import cli

    seen: list[bool] = []
    monkeypatch.setattr(
        cli,
        "COMMANDS",
        tuple(
            c._replace(run=lambda a: seen.append(sys.stdout.isatty()) or 0) if c.name == "tradeoff" else c
            for c in cli.COMMANDS
        ),
    )
    monkeypatch.setattr(sys, "stdout", None)
    assert main(COMMAND) == 0
    monkeypatch.undo()
    assert seen == [False]
