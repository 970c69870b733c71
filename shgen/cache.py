"""The coefficient cache of `shgen build`: a projection remembered by everything it depends on.

An entry is untrusted input like any other file: a folder shared between builds can hold a
damaged entry, another map's entry under this map's name, or text planted to reach a banner.
So an entry proves what it holds before it is used:
- it records its whole key (shgen's version, the order, every input's sha256 and every image
  option with its type) and is used only when that key is this request's, byte for byte;
- it records the sha256 of its content, and the content must be exactly the coefficient file
  text shgen writes for the values parsed from it (so a hit gives the bytes a miss gives);
- it must be a regular file owned by this user and writable by no one else.
Anything else is a miss: the inputs are projected again, a warning says why, and the entry is
written anew.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from shgen import diagnostics
from shgen.coefficients import CoefficientSet, coefficient_file_text, parse_coefficient_text
from shgen.errors import ShgenError
from shgen.images import file_sha256
from shgen.inputs import ImageOptions, is_coefficient_file, load_coefficients
from shgen.reading import NotOurs, read_own_text
from shgen.userdirs import cache_root, remember
from shgen.version import __version__

FORMAT = "shgen coefficient cache 2"


def cache_folder() -> Path:
    return cache_root() / "shgen" / "coefficients"


def _spelled(value: object) -> object:
    """An option's value with its type, so that None, "None" and 3 vs "3" are different keys."""
    if value is None or isinstance(value, bool | int | float | str):
        return [type(value).__name__, value]
    return [type(value).__name__, repr(value)]  # frozen dataclasses (a Rotation): exact reprs


def cache_key(paths: list[str], digests: list[str], order: int, image: ImageOptions) -> str:
    """Everything a projection depends on, spelled unambiguously (JSON, sorted keys)."""
    options = {name: _spelled(value) for name, value in image.values().items()}
    key = {"format": FORMAT, "shgen": __version__, "order": order, "inputs": digests, "options": options}
    del paths  # where the inputs are does not change what they hold
    return json.dumps(key, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _entry_path(cache: Path, key: str) -> Path:
    return cache / f"{hashlib.sha256(key.encode('utf-8')).hexdigest()[:40]}.json"


def read_entry(entry: Path, key: str, paths: list[str], digests: list[str]) -> CoefficientSet:
    """The coefficients an entry holds, or ValueError/ShgenError saying why it is not a hit."""
    try:
        document = json.loads(read_own_text(entry, what="cache entry"))
    except NotOurs as error:
        raise ValueError(str(error)) from None
    if not isinstance(document, dict) or set(document) != {"key", "content_sha256", "content"}:
        raise ValueError("it is not a shgen cache entry")
    if document["key"] != key:
        raise ValueError("it was made for other inputs or options")
    content = document["content"]
    if not isinstance(content, str) or _digest(content) != document["content_sha256"]:
        raise ValueError("its content does not match its digest")
    stored = parse_coefficient_text(content, "cache entry", digests[0], keep_details=True)
    if coefficient_file_text(stored) != content:
        raise ValueError("its content is not what shgen writes for the values in it")
    if [source.sha256 for source in stored.sources] != digests:
        raise ValueError("it names other inputs")
    return stored.renamed(paths, digests)


def cached_coefficients(paths: list[str], order: int, image: ImageOptions, cache: Path | None) -> CoefficientSet:
    """load_coefficients, remembered by everything it depends on (see the module's account)."""
    if cache is None or is_coefficient_file(paths[0]):
        return load_coefficients(paths, order, image)
    digests = [file_sha256(Path(p)) for p in paths]
    key = cache_key(paths, digests, order, image)
    entry = _entry_path(cache, key)
    if os.path.lexists(entry):
        try:
            return read_entry(entry, key, paths, digests)
        except (ValueError, ShgenError, RecursionError) as error:
            diagnostics.warn(f"cache entry {entry.name} ignored and rebuilt: {_reason(error)}")
    coefficients = load_coefficients(paths, order, image, digests)
    _write_entry(entry, key, coefficients)
    return coefficients


def _digest(content: str) -> str:
    return hashlib.sha256(content.encode("utf-8")).hexdigest()


def _reason(error: BaseException) -> str:
    if isinstance(error, json.JSONDecodeError):
        return "it is not valid JSON"
    if isinstance(error, RecursionError):
        return "it is nested too deeply"
    return str(error)


def _write_entry(entry: Path, key: str, coefficients: CoefficientSet) -> None:
    content = coefficient_file_text(coefficients)
    document = {"key": key, "content_sha256": _digest(content), "content": content}
    remember(entry, json.dumps(document, indent=1) + "\n")
