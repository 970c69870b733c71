"""Warnings for the user: one line each on stderr, the run goes on.

They are held until the command has succeeded: a run that fails prints its one error line and
nothing else.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

from shgen.atomic import escaped

_pending: list[str] = []
_silenced = 0
_recordings: list[list[str]] = []


_WARNING = "shgen: warning: "


def _hold(line: str) -> None:
    line = escaped(line)  # a path or a name from a file never moves the cursor or turns text
    for recording in _recordings:
        recording.append(line)
    if _silenced and line.startswith(_WARNING):
        return
    if line not in _pending:  # a command says each thing once, however often it meets it
        _pending.append(line)


def warn(message: str) -> None:
    _hold(_WARNING + " ".join(message.split()))


def note(message: str) -> None:
    """Information the user asked for (what --max-error chose), held like a warning."""
    _hold(f"shgen: {' '.join(message.split())}")


@contextmanager
def recording() -> Iterator[list[str]]:
    """Every line said inside the block (silenced or not), for a result remembered with what
    computing it said: `say_again` then says it for each later use."""
    said: list[str] = []
    _recordings.append(said)
    try:
        yield said
    finally:  # by identity: an outer recording may hold the same lines
        del _recordings[next(k for k, kept in enumerate(_recordings) if kept is said)]


def say_again(lines: Sequence[str]) -> None:
    for line in lines:
        _hold(line)


def pending() -> list[str]:
    """The lines held so far (for a batch that reports them per probe)."""
    return list(_pending)


def flush() -> None:
    """Print the warnings held so far (after success)."""
    try:
        if sys.stderr is not None:  # None: closed before shgen started, so nowhere to warn
            for line in _pending:
                print(line, file=sys.stderr)
    except (OSError, ValueError):
        pass  # a closed or full stderr loses the warnings, never the result
    _pending.clear()


def discard() -> None:
    _pending.clear()


@contextmanager
def silenced() -> Iterator[None]:
    """For re-deriving what was already warned about (validate re-reads the inputs)."""
    global _silenced
    _silenced += 1
    try:
        yield
    finally:
        _silenced -= 1
