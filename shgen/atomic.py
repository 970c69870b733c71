"""Outputs that lose nothing: every path is checked before any work, and every file is at
every moment either old or new, never half-written.

Each file is first written to an anonymous file in its target folder (O_TMPFILE: it has no
name, so a process killed while writing leaves nothing behind), and only when every file of
the command is complete is each one given a name and renamed over its target, one after the
other. A failure before the renames leaves every existing output byte for byte as it was; a
kill during them can leave some files new and the rest old, each whole.
"""

from __future__ import annotations

import errno
import os
import re
import stat
import unicodedata
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

from shgen.errors import ShgenError

# Characters that must never reach a generated file's comments or a terminal line: controls,
# format characters (bidirectional overrides), undecodable bytes, line and paragraph separators.
_UNSAFE_CATEGORIES = {"Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"}
_ASCII_CONTROL = re.compile(r"[\x00-\x1f\x7f]")
_TEMPORARY_PREFIX = ".shgen-"


def shown(text: str) -> str:
    """A path or name as one safe line: quoted, with anything unsafe escaped."""
    return ascii(text) if not is_safe_text(text) else repr(text)


def escaped(text: str) -> str:
    """Text for a terminal line: every unsafe character (an escape, a bidi override, a line
    separator) written as \\uXXXX, the rest as it is."""
    if is_safe_text(text):
        return text
    return "".join(f"\\u{ord(c):04x}" if unicodedata.category(c) in _UNSAFE_CATEGORIES else c for c in text)


def is_safe_text(text: str) -> bool:
    if text.isascii():  # the usual case, at C speed: in ASCII only the C0 controls and DEL are unsafe
        return _ASCII_CONTROL.search(text) is None
    return not any(unicodedata.category(c) in _UNSAFE_CATEGORIES for c in text)


def check_safe_text(text: str, what: str) -> None:
    """Refuse a path or name that could end a comment line or hide text in a generated file."""
    if not is_safe_text(text):
        bad = next(c for c in text if unicodedata.category(c) in _UNSAFE_CATEGORIES)
        raise ShgenError(
            f"{what} {shown(text)} contains the character U+{ord(bad):04X}, which shgen does not write into"
            " files or banners; rename it"
        )


class Output(NamedTuple):
    """A file a command will write, checked before any work."""

    path: Path
    option: str  # how the user named it: -o, --constants, --json, --plot
    extensions: tuple[str, ...] = ()  # the endings it may have; empty: any

    def describe(self) -> str:
        return f"{self.option} {shown(str(self.path))}"


def identity(path: Path) -> tuple[object, ...]:
    """What makes two paths one file: the device and inode where it exists (symlinks and hard
    links included), else the resolved path (./sub/..)."""
    try:
        status = os.stat(path)
        return (status.st_dev, status.st_ino)
    except (OSError, ValueError):
        return (os.path.realpath(path),)


def check_outputs(outputs: Sequence[Output], inputs: Sequence[str | Path] = ()) -> None:
    """Refuse, before any work, paths that could not be written into a banner, and outputs that
    would overwrite an input or each other, that have an unknown extension, or whose folder is
    missing or not writable."""
    for given in inputs:
        check_safe_text(str(given), "input path")
    inputs_by_identity = {identity(Path(given)): given for given in inputs}
    earlier: dict[tuple[object, ...], Output] = {}
    for output in outputs:
        check_safe_text(str(output.path), f"{output.option} path")
        _check_target(output)
        key = identity(output.path)
        if key in inputs_by_identity:
            given = inputs_by_identity[key]
            raise ShgenError(f"{output.describe()} is the input {shown(str(given))}: it would be overwritten")
        if key in earlier:
            raise ShgenError(f"{output.describe()} and {earlier[key].describe()} are the same file")
        earlier[key] = output


def _check_target(output: Output) -> None:
    path = output.path
    name = path.name
    if output.extensions and not name.lower().endswith(output.extensions):
        raise ShgenError(f"{output.describe()}: expected a file ending in {' or '.join(output.extensions)}")
    directory = path.parent if str(path.parent) else Path(".")
    try:
        if not directory.is_dir():
            raise ShgenError(f"{output.describe()}: the output folder {shown(str(directory))} does not exist")
        if path.is_dir():
            raise ShgenError(f"{output.describe()}: is a folder, not a file")
        _check_replaceable(output)
        limit = os.pathconf(directory, "PC_NAME_MAX")
    except OSError as error:
        raise ShgenError(f"{output.describe()}: {error.strerror or error}") from None
    if len(os.fsencode(name)) + len(_TEMPORARY_PREFIX) + 16 > limit:
        raise ShgenError(f"{output.describe()}: the file name is too long here (the limit is {limit} bytes)")
    if not os.access(directory, os.W_OK | os.X_OK):
        raise ShgenError(f"{output.describe()}: the folder {shown(str(directory))} is not writable")


def _check_replaceable(output: Output) -> None:
    """An existing output is replaced only where it is a regular file its owner may write: a
    symbolic link (whose target someone chose), a FIFO or a device is not shgen's to replace, and
    a read-only file says that someone meant it to stay."""
    try:
        status = os.lstat(output.path)
    except FileNotFoundError:
        return
    if stat.S_ISLNK(status.st_mode):
        raise ShgenError(f"{output.describe()}: is a symbolic link; shgen replaces only regular files")
    if not stat.S_ISREG(status.st_mode):
        raise ShgenError(f"{output.describe()}: exists and is not a regular file; shgen replaces only regular files")
    if not status.st_mode & stat.S_IWUSR:
        raise ShgenError(f"{output.describe()}: is read-only; make it writable to let shgen replace it")


_AT_FDCWD, _AT_SYMLINK_FOLLOW = -100, 0x400


def _link_anonymous(descriptor: int, path: Path) -> None:
    """Give an O_TMPFILE file a name: linkat through /proc with AT_SYMLINK_FOLLOW (os.link
    would link the /proc symlink itself)."""
    import ctypes  # here: only a write needs it, not the checks before one

    libc = ctypes.CDLL(None, use_errno=True)
    source = os.fsencode(f"/proc/self/fd/{descriptor}")
    if libc.linkat(_AT_FDCWD, source, _AT_FDCWD, os.fsencode(path), _AT_SYMLINK_FOLLOW) != 0:
        number = ctypes.get_errno()
        raise OSError(number, os.strerror(number), str(path))


class _Pending:
    """One output written but not yet named: an anonymous file, or a hidden temporary where
    the file system has no O_TMPFILE."""

    def __init__(self, path: Path, data: bytes) -> None:
        self.path = path
        directory = path.parent if str(path.parent) else Path(".")
        self.directory = directory
        self.descriptor: int | None = None
        self.temporary: Path | None = None
        try:
            self.descriptor = os.open(directory, os.O_TMPFILE | os.O_WRONLY, 0o666)
        except (AttributeError, OSError) as error:
            if isinstance(error, OSError) and error.errno not in (errno.EOPNOTSUPP, errno.EISDIR, errno.EINVAL):
                raise
            self.temporary = directory / f"{_TEMPORARY_PREFIX}{os.getpid()}-{path.name}"
            self.descriptor = os.open(self.temporary, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666)
        view = memoryview(data)
        while view:
            view = view[os.write(self.descriptor, view) :]
        os.fsync(self.descriptor)

    def commit(self) -> None:
        assert self.descriptor is not None
        if self.temporary is None:
            self.temporary = self.directory / f"{_TEMPORARY_PREFIX}{os.getpid()}-{self.path.name}"
            _link_anonymous(self.descriptor, self.temporary)
        os.replace(self.temporary, self.path)
        self.temporary = None

    def discard(self) -> None:
        if self.temporary is not None:
            self.temporary.unlink(missing_ok=True)
            self.temporary = None

    def close(self) -> None:
        if self.descriptor is not None:
            os.close(self.descriptor)
            self.descriptor = None


def write_files(files: Sequence[tuple[Path, str | bytes]]) -> None:
    """Write every file whole, then rename each over its target: a failure while writing changes
    none; each file is old or new."""
    pending: list[_Pending] = []
    try:
        for path, content in files:
            data = content.encode("utf-8") if isinstance(content, str) else content
            try:
                pending.append(_Pending(path, data))
            except OSError as error:
                raise ShgenError(f"{shown(str(path))}: cannot write: {error.strerror or error}") from None
        for item in pending:
            try:
                item.commit()
            except OSError as error:
                raise ShgenError(f"{shown(str(item.path))}: cannot write: {error.strerror or error}") from None
    finally:
        for item in pending:
            item.discard()
            item.close()
