"""The build cache's key, spelled out: compact JSON with sorted keys, every image option as
[its type's name, its value] (a rotation as its exact repr), so that an entry written by one
shgen is found by another of the same version and format, and 3, "3" and None never collide.
A change to the spelling is a change of FORMAT."""

from __future__ import annotations

from shgen.cache import FORMAT, cache_key
from shgen.frames import Rotation
from shgen.inputs import ImageOptions
from shgen.version import __version__

DIGEST = "ab" * 32


def _expected(options: str, order: int = 3) -> str:
    return (
        f'{{"format":"{FORMAT}","inputs":["{DIGEST}"],"options":{{{options}}},"order":{order},"shgen":"{__version__}"}}'
    )


def test_the_key_of_the_default_options() -> None:
    options = (
        '"colorspace":["str","auto"],"layer":["NoneType",null],"layout":["str","auto"],"lights":["int",0],'
        '"max_pixels":["int",134217728],"negative":["str","keep"],"nonfinite":["str","error"],'
        '"rotate":["NoneType",null]'
    )
    assert cache_key(["a.exr"], [DIGEST], 3, ImageOptions()) == _expected(options)


def test_the_key_of_a_rotation_a_layer_and_automatic_lights() -> None:
    image = ImageOptions().with_values(rotate=Rotation(30.0, 0.0, -12.5), lights="auto", layer="diffuse")
    options = (
        '"colorspace":["str","auto"],"layer":["str","diffuse"],"layout":["str","auto"],"lights":["str","auto"],'
        '"max_pixels":["int",134217728],"negative":["str","keep"],"nonfinite":["str","error"],'
        '"rotate":["Rotation","Rotation(yaw=30.0, pitch=0.0, roll=-12.5)"]'
    )
    assert cache_key(["elsewhere/b.exr"], [DIGEST], 9, image) == _expected(options, order=9)


def test_an_entry_is_named_by_forty_hex_digits_of_its_keys_sha256(tmp_path) -> None:
    import hashlib

    from shgen.cache import _entry_path

    key = cache_key(["a.exr"], [DIGEST], 3, ImageOptions())
    named = _entry_path(tmp_path, key)
    assert named == tmp_path / (hashlib.sha256(key.encode()).hexdigest()[:40] + ".json")
