"""Output files appear whole or not at all: written to a temporary file, then renamed."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from shgen.errors import ShgenError


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current


def write_all_atomic(outputs: list[tuple[Path, str]]) -> None:
    """Several files that belong together; each appears whole (checked before any is written)."""
    for path, _ in outputs:
        _check_target(path)
    for path, text in outputs:
        write_text_atomic(path, text)


def _check_target(path: Path) -> None:
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise ShgenError(f"{path}: the output folder {directory} does not exist")
    if path.is_dir():
        raise ShgenError(f"{path}: is a folder, not a file")


def write_text_atomic(path: Path, text: str) -> None:
    _check_target(path)
    directory = path.parent if str(path.parent) else Path(".")
    descriptor, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(descriptor, "w", encoding="utf-8", newline="\n") as stream:
            stream.write(text)
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes it private; a normal file is not
        os.replace(temporary, path)
    except OSError as error:
        Path(temporary).unlink(missing_ok=True)
        raise ShgenError(f"{path}: cannot write: {error.strerror or error}") from None
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
