"""The one way shgen opens a file for reading: only a regular file, and never more of it than a
bound. A FIFO would block the open or the read forever, /dev/zero would never end, a folder or
a device is not a document: each is refused before a byte is read, in one line.

The file is opened without blocking (O_NONBLOCK: opening a FIFO that has no writer returns at
once) and without following it into a terminal (O_NOCTTY), and its kind is taken from the open
descriptor (fstat), so a path swapped for a FIFO between a check and the open is still caught.
"""

from __future__ import annotations

import os
import stat
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from shgen.atomic import is_safe_text
from shgen.errors import ShgenError

MiB = 1 << 20
# The largest documents shgen reads whole; images are read by their decoder, in strips.
TEXT_LIMIT = 64 * MiB  # coefficient files, engine files, snippets, constants
CONFIG_LIMIT = 8 * MiB


def named(path: Path | str) -> str:
    """A path for a message: as given, or escaped where it holds a control or format character."""
    text = str(path)
    return text if is_safe_text(text) else ascii(text)


def _kind(mode: int) -> str:
    for test, name in (
        (stat.S_ISDIR, "a folder"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return name
    return "neither file nor folder"


def _refusal(path: Path, error: OSError) -> ShgenError:
    import errno

    if error.errno == errno.ENOENT:
        return ShgenError(f"{named(path)}: no such file")
    if error.errno == errno.ELOOP:
        return ShgenError(f"{named(path)}: cannot read: a symbolic link loop")
    return ShgenError(f"{named(path)}: cannot read: {error.strerror or error}")


@contextmanager
def opened(path: Path | str) -> Iterator[tuple[int, int]]:
    """(descriptor, size) of a regular file opened for reading; anything else refused."""
    path = Path(path)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC)
    except OSError as error:
        raise _refusal(path, error) from None
    try:
        status = os.fstat(descriptor)
        if not stat.S_ISREG(status.st_mode):
            raise ShgenError(f"{named(path)}: not a file ({_kind(status.st_mode)}): shgen reads only regular files")
        os.set_blocking(descriptor, True)
        yield descriptor, status.st_size
    finally:
        os.close(descriptor)


def check_regular(path: Path | str) -> None:
    """Refuse, before a decoder opens it by name, anything but a readable regular file."""
    with opened(path):
        pass


def read_bytes(path: Path | str, limit: int = TEXT_LIMIT, what: str = "file") -> bytes:
    """The whole of a regular file of at most `limit` bytes."""
    with opened(path) as (descriptor, size):
        return _read_all(descriptor, size, Path(path), limit, what)


def _read_all(descriptor: int, size: int, path: Path, limit: int, what: str) -> bytes:
    if size > limit:
        raise ShgenError(f"{named(path)}: {size} bytes, more than shgen reads in one {what} ({limit} bytes)")
    chunks, total = [], 0
    while True:
        try:
            chunk = os.read(descriptor, min(MiB, limit + 1 - total))
        except OSError as error:
            raise _refusal(path, error) from None
        if not chunk:
            break
        chunks.append(chunk)
        total += len(chunk)
        if total > limit:  # a file that grows while it is read
            raise ShgenError(f"{named(path)}: more than shgen reads in one {what} ({limit} bytes)")
    return b"".join(chunks)


def _decoded(data: bytes, path: Path | str) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ShgenError(f"{named(path)}: not UTF-8 text (byte {error.start})") from None


def read_text(path: Path | str, limit: int = TEXT_LIMIT, what: str = "file") -> str:
    """A regular file as UTF-8 text (refused, in one line, where it is not UTF-8)."""
    return _decoded(read_bytes(path, limit, what), path)


class NotOurs(ShgenError):
    """A file that another user owns, or that others may write: not to be trusted as ours."""


def read_own_text(path: Path | str, limit: int = TEXT_LIMIT, what: str = "file") -> str:
    """read_text of a file this user owns and no one else may write, judged and read through one
    open descriptor (checking one open and reading another would let the file be swapped in
    between); NotOurs where it is someone else's."""
    with opened(path) as (descriptor, size):
        status = os.fstat(descriptor)
        if status.st_uid != os.getuid():
            raise NotOurs("it belongs to another user")
        if status.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
            raise NotOurs("others may write it")
        return _decoded(_read_all(descriptor, size, Path(path), limit, what), path)


def blocks(path: Path | str, size: int = MiB) -> Iterator[bytes]:
    """A regular file's bytes a block at a time (for hashing an image of any size)."""
    with opened(path) as (descriptor, _):
        while True:
            try:
                block = os.read(descriptor, size)
            except OSError as error:
                raise _refusal(Path(path), error) from None
            if not block:
                return
            yield block
