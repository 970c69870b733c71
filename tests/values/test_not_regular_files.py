"""What shgen says of a path that is not a regular file: its kind, in words, for each kind the
system has, and the same through a command."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from shgen.errors import ShgenError
from shgen.reading import _kind, read_bytes


@pytest.mark.parametrize(
    ("mode", "words"),
    [
        (stat.S_IFDIR, "a folder"),
        (stat.S_IFIFO, "a FIFO"),
        (stat.S_IFCHR, "a character device"),
        (stat.S_IFBLK, "a block device"),
        (stat.S_IFSOCK, "a socket"),
        (stat.S_IFLNK, "neither file nor folder"),
    ],
)
def test_each_kind_is_named(mode: int, words: str) -> None:
    assert _kind(mode | 0o644) == words


def test_a_folder_a_fifo_and_a_device_are_refused_by_kind(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    for path, words in ((tmp_path, "a folder"), (fifo, "a FIFO"), (Path("/dev/null"), "a character device")):
        with pytest.raises(ShgenError) as raised:
            read_bytes(path)
        assert str(raised.value) == f"{path}: not a file ({words}): shgen reads only regular files"
