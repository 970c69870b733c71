"""The projection cache (shgen.cache) entry by entry: a second read is a hit, silent and without
reading the image, and names the files as given this time; an entry whose record of its sources
is not one to six {path, sha256} pairs is ignored and rebuilt, with that reason said once, even
when its content digest has been made to match."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
from conftest import write_exr

from shgen import cache, diagnostics
from shgen.coefficients import SourceFile
from shgen.inputs import ImageOptions


@pytest.fixture
def quiet():
    diagnostics.discard()
    yield
    diagnostics.discard()


def _faces(folder: Path) -> list[str]:
    rng = np.random.default_rng(8)
    return [str(write_exr(folder / f"face{k}.exr", (1.0 + rng.random((8, 8, 3))).astype(np.float32))) for k in range(6)]


def _no_reading(*_: object) -> None:
    raise AssertionError("a hit reads no image")


def _entry_of(tmp_path: Path) -> tuple[list[str], Path, Path, object]:
    """A map, a cache holding its one entry, the entry, and the coefficients it holds."""
    store = tmp_path / "cache"
    store.mkdir()
    paths = [str(write_exr(tmp_path / "sky.exr", np.random.default_rng(3).random((16, 32, 3)).astype(np.float32)))]
    first = cache.cached_coefficients(paths, 2, ImageOptions(), store)
    (entry,) = store.iterdir()
    return paths, store, entry, first


@pytest.mark.parametrize("count", [1, 6])
def test_a_second_read_is_a_silent_hit_named_as_given(tmp_path: Path, monkeypatch, quiet: None, count: int) -> None:
    store = tmp_path / "cache"
    store.mkdir()
    if count == 1:
        paths = [str(write_exr(tmp_path / "sky.exr", np.random.default_rng(2).random((16, 32, 3)).astype(np.float32)))]
    else:
        paths = _faces(tmp_path)
    first = cache.cached_coefficients(paths, 3, ImageOptions(), store)
    assert len(list(store.iterdir())) == 1
    moved = tmp_path / "elsewhere"
    moved.mkdir()
    again = []
    for path in paths:
        target = moved / Path(path).name
        target.write_bytes(Path(path).read_bytes())
        again.append(str(target))
    monkeypatch.setattr(cache, "load_coefficients", _no_reading)
    hit = cache.cached_coefficients(again, 3, ImageOptions(), store)
    assert diagnostics.pending() == []
    assert np.array_equal(hit.values, first.values)
    digests = [hashlib.sha256(Path(p).read_bytes()).hexdigest() for p in paths]
    assert hit.sources == tuple(SourceFile(p, d) for p, d in zip(again, digests, strict=True))


def _tampered(entry: Path, change) -> None:
    document = json.loads(entry.read_text())
    content = json.loads(document["content"])
    change(content)
    text = json.dumps(content)
    document["content"] = text
    document["content_sha256"] = hashlib.sha256(text.encode("utf-8")).hexdigest()
    entry.write_text(json.dumps(document))


SOURCES = "'sources' must list the one to six files it was made from"
EACH = "each source is {'path': a file name, 'sha256': 64 hex digits}"


def _set(key: str, value: object):
    def change(content: dict) -> None:
        if value is KeyError:
            del content[key]
        else:
            content[key] = value

    return change


def _source(field: str, value: object):
    def change(content: dict) -> None:
        content["sources"][0][field] = value

    return change


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        (_set("sources", KeyError), SOURCES),
        (_set("sources", {"path": "a"}), SOURCES),
        (_set("sources", []), SOURCES),
        (lambda c: c.update(sources=c["sources"] * 7), SOURCES),
        (lambda c: c.update(sources=["sky.exr"]), EACH),
        (_source("path", 5), EACH),
        (_source("path", "sky\x1b[2J.exr"), EACH),
        (_source("sha256", None), EACH),
        (_source("sha256", "ab" * 31), EACH),
        (_source("sha256", "AB" * 32), EACH),
    ],
)
def test_an_entry_whose_sources_are_not_a_record_is_rebuilt(tmp_path: Path, quiet: None, change, reason: str) -> None:
    paths, store, entry, first = _entry_of(tmp_path)
    _tampered(entry, change)
    rebuilt = cache.cached_coefficients(paths, 2, ImageOptions(), store)
    assert diagnostics.pending() == [
        f"shgen: warning: cache entry {entry.name} ignored and rebuilt: cache entry: {reason}"
    ]
    assert np.array_equal(rebuilt.values, first.values)
    assert cache.cached_coefficients(paths, 2, ImageOptions(), store).sources == first.sources  # mended


DETAILS = "'layout' and 'encoding' are not what shgen writes"
SIZE = "the map's size is not what shgen writes"
TEXT = "its content is not what shgen writes for the values in it"


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        (_set("layout", "auto"), DETAILS),
        (_set("layout", "sphere"), DETAILS),
        (_set("encoding", "float"), DETAILS),
        (_set("encoding", ["float", "hdr"]), DETAILS),
        (_set("encoding", ["float", "linear", "srgb"]), TEXT),  # a record shgen could write: read, then unlike
        (_set("size", [32]), SIZE),
        (_set("size", 5), SIZE),
        (_set("size", [0, 16]), SIZE),
        (_set("size", [True, 16]), SIZE),
        (_set("size", [2**31, 16]), SIZE),
        (_set("size", [2**31 - 1, 16]), TEXT),
        (_set("size", [1, 16]), TEXT),
    ],
)
def test_an_entry_whose_details_are_not_a_record_is_rebuilt(tmp_path: Path, quiet: None, change, reason: str) -> None:
    paths, store, entry, first = _entry_of(tmp_path)
    _tampered(entry, change)
    rebuilt = cache.cached_coefficients(paths, 2, ImageOptions(), store)
    where = "" if reason == TEXT else "cache entry: "
    assert diagnostics.pending() == [f"shgen: warning: cache entry {entry.name} ignored and rebuilt: {where}{reason}"]
    assert np.array_equal(rebuilt.values, first.values)


def test_a_cube_entry_records_its_face_size(tmp_path: Path, monkeypatch, quiet: None) -> None:
    store = tmp_path / "cache"
    store.mkdir()
    paths = _faces(tmp_path)
    cache.cached_coefficients(paths, 2, ImageOptions(), store)
    (entry,) = store.iterdir()
    content = json.loads(json.loads(entry.read_text())["content"])
    assert content["layout"] == "faces" and content["face_size"] == 8
    _tampered(entry, _set("face_size", 0))
    cache.cached_coefficients(paths, 2, ImageOptions(), store)
    assert diagnostics.pending() == [
        f"shgen: warning: cache entry {entry.name} ignored and rebuilt: cache entry: {SIZE}"
    ]


def test_an_entry_with_lights_is_a_silent_hit(tmp_path: Path, monkeypatch, quiet: None) -> None:
    store = tmp_path / "cache"
    store.mkdir()
    pixels = np.full((32, 64, 3), 0.2, np.float32)
    pixels[10, 20] = 5000.0  # a sun
    paths = [str(write_exr(tmp_path / "sun.exr", pixels))]
    options = ImageOptions.from_values({"lights": 1})
    first = cache.cached_coefficients(paths, 2, options, store)
    assert first.lights and "light_search" in first.details
    monkeypatch.setattr(cache, "load_coefficients", _no_reading)
    hit = cache.cached_coefficients(paths, 2, options, store)
    assert diagnostics.pending() == [] and hit.lights == first.lights and hit.details == first.details


@pytest.mark.parametrize(
    ("text", "reason"), [("{", "it is not valid JSON"), ("[" * 200000 + "]" * 200000, "it is nested too deeply")]
)
def test_an_entry_that_is_not_json_is_rebuilt_saying_why(tmp_path: Path, quiet: None, text: str, reason: str) -> None:
    paths, store, entry, _ = _entry_of(tmp_path)
    entry.write_text(text)
    cache.cached_coefficients(paths, 2, ImageOptions(), store)
    assert diagnostics.pending() == [f"shgen: warning: cache entry {entry.name} ignored and rebuilt: {reason}"]


def _rewritten(entry: Path, change) -> None:
    document = json.loads(entry.read_text())
    change(document)
    entry.write_text(json.dumps(document))


def _other_inputs(document: dict) -> None:
    # the key is kept, the recorded digest changed in shgen's own spelling of the file
    content = document["content"]
    digest = json.loads(content)["sources"][0]["sha256"]
    document["content"] = content.replace(digest, "0" * 64)
    document["content_sha256"] = hashlib.sha256(document["content"].encode("utf-8")).hexdigest()


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        (lambda d: d.clear(), "it is not a shgen cache entry"),
        (lambda d: d.update(extra=1), "it is not a shgen cache entry"),
        (lambda d: d.update(key="another"), "it was made for other inputs or options"),
        (lambda d: d.update(content=d["content"] + " "), "its content does not match its digest"),
        (lambda d: d.update(content=5), "its content does not match its digest"),
        (_other_inputs, "it names other inputs"),
    ],
)
def test_each_way_an_entry_is_not_a_hit_is_said(tmp_path: Path, quiet: None, change, reason: str) -> None:
    paths, store, entry, _ = _entry_of(tmp_path)
    _rewritten(entry, change)
    cache.cached_coefficients(paths, 2, ImageOptions(), store)
    assert diagnostics.pending() == [f"shgen: warning: cache entry {entry.name} ignored and rebuilt: {reason}"]


def test_an_entry_not_the_users_own_is_not_read(tmp_path: Path, quiet: None) -> None:
    paths, store, entry, _ = _entry_of(tmp_path)
    entry.chmod(0o664)
    cache.cached_coefficients(paths, 2, ImageOptions(), store)
    assert diagnostics.pending() == [
        f"shgen: warning: cache entry {entry.name} ignored and rebuilt: others may write it"
    ]


def test_an_entry_too_large_is_said_to_be_a_cache_entry(tmp_path: Path, quiet: None) -> None:
    from shgen.reading import TEXT_LIMIT

    paths, store, entry, _ = _entry_of(tmp_path)
    with open(entry, "r+b") as handle:
        handle.truncate(TEXT_LIMIT + 1)
    cache.cached_coefficients(paths, 2, ImageOptions(), store)
    (line,) = diagnostics.pending()
    assert line.endswith(f"{TEXT_LIMIT + 1} bytes, more than shgen reads in one cache entry ({TEXT_LIMIT} bytes)")


def test_an_entry_is_written_as_shgen_writes_it(tmp_path: Path, quiet: None) -> None:
    _, _, entry, _ = _entry_of(tmp_path)
    text = entry.read_text()
    document = json.loads(text)
    assert list(document) == ["key", "content_sha256", "content"]
    assert text == json.dumps(document, indent=1) + "\n"  # the same bytes for the same projection
