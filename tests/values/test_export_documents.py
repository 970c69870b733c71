"""The whole document each JSON engine profile writes, field by field as the engine's loader
reads it: three.js's ObjectLoader format for a LightProbe (metadata version 4.7, an identity
matrix, white at intensity 1, the 27 `sh` numbers, a uuid from those numbers), and Unity's seven
shader constants and SphericalHarmonicsL2, both indented by two spaces. The numbers themselves
are held to the engines' own code elsewhere (tests/test_engine_three.py, test_profile_unity.py);
here every other byte is."""

from __future__ import annotations

import hashlib
import json
import uuid
from pathlib import Path

import numpy as np
import pytest

import shgen

UNITY_CONSTANTS = [f"unity_SH{block}{c}" for block in "AB" for c in "rgb"] + ["unity_SHC"]


@pytest.fixture
def image(tmp_path: Path) -> Path:
    from conftest import write_exr

    rng = np.random.default_rng(4)
    return write_exr(tmp_path / "sky map.exr", (0.5 + rng.random((16, 32, 3))).astype(np.float32))


def test_three_writes_a_light_probe_object_as_its_loader_reads_it(image: Path) -> None:
    text = shgen.export(image, profile="three")
    sh = json.loads(text)["object"]["sh"]
    assert len(sh) == 27 and all(isinstance(v, float) for v in sh)
    digest = hashlib.sha256(json.dumps(sh).encode("ascii")).hexdigest()
    expected = {
        "metadata": {"version": 4.7, "type": "Object", "generator": "shgen"},
        "object": {
            "uuid": str(uuid.UUID(digest[:32])),
            "type": "LightProbe",
            "name": "shgen",
            "layers": 1,
            "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
            "up": [0, 1, 0],
            "color": 16777215,
            "intensity": 1,
            "sh": sh,
            "userData": {"shgen": {"texture": "equirect", "sources": [str(image)]}},
        },
    }
    assert text == json.dumps(expected, indent=2) + "\n"
    assert shgen.export(image, profile="three") == text  # the same file every time


def test_unity_writes_its_constants_and_the_l2_array(image: Path) -> None:
    text = shgen.export(image, profile="unity")
    document = json.loads(text)
    assert list(document) == ["generator", "texture", *UNITY_CONSTANTS, "SphericalHarmonicsL2"]
    expected = {
        "generator": "shgen",
        "texture": "equirect",
        **{name: document[name] for name in UNITY_CONSTANTS},
        "SphericalHarmonicsL2": document["SphericalHarmonicsL2"],
    }
    assert text == json.dumps(expected, indent=2) + "\n"
    assert all(len(document[name]) == 4 for name in UNITY_CONSTANTS) and len(document["SphericalHarmonicsL2"]) == 27
    assert document["unity_SHC"][3] == 1.0
