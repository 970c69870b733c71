"""Where shgen keeps what it remembers for the user: one rule for every cache."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from shgen.atomic import write_files
from shgen.errors import ShgenError


def cache_root() -> Path:
    """The user's cache folder: $XDG_CACHE_HOME when it is an absolute path, ~/.cache otherwise
    (the XDG base directory specification ignores a relative one: it would name a different
    folder in every working directory, one a stranger's checkout may hold)."""
    given = os.environ.get("XDG_CACHE_HOME", "")
    if given and os.path.isabs(given):
        return Path(given)
    return Path.home() / ".cache"


def remember(entry: Path, text: str) -> None:
    """Write a cache entry: this user's alone (its folder 0700, the file 0600), whole or not at
    all, never over something that is not a regular file; a cache that cannot be written only
    costs time, so any failure is silent."""
    try:
        entry.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
        if os.path.lexists(entry) and not stat.S_ISREG(os.lstat(entry).st_mode):
            return  # something that is not a file stands there: leave it
        write_files([(entry, text)])
        os.chmod(entry, 0o600)
    except (OSError, ShgenError):
        pass
