"""Where shgen keeps what it remembers for the user: one rule for every cache."""

from __future__ import annotations

import os
from pathlib import Path


def cache_root() -> Path:
    """The user's cache folder: $XDG_CACHE_HOME when it is an absolute path, ~/.cache otherwise
    (the XDG base directory specification ignores a relative one: it would name a different
    folder in every working directory, one a stranger's checkout may hold)."""
    given = os.environ.get("XDG_CACHE_HOME", "")
    if given and os.path.isabs(given):
        return Path(given)
    return Path.home() / ".cache"
