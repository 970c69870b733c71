"""The glTF light as files: EXT_lights_image_based's light, its prefiltered specular cube as
RGBD PNGs (beside the light's own file, or inside it as data URIs), and a minimal
self-contained .gltf whose scene uses it.

Faces come in the extension's order (+X, -X, +Y, -Y, +Z, -Z), each flipped top to bottom as it
asks ("to correspond with the way glTF references texture space"): Babylon's loader uploads
them with UNPACK_FLIP_Y, so that an image's bottom row is the face's t = 0 row of the GL table,
the top row of CONVENTIONS' face.
"""

from __future__ import annotations

import base64
import json
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import quote

import numpy as np

from shgen import rgbd
from shgen.coefficients import CoefficientSet
from shgen.diagnostics import note
from shgen.frames import Rotation
from shgen.layouts import EnvironmentMap
from shgen.profiles import PROFILES, GltfProfile
from shgen.specular import mip_sizes, specular_cube

EXTENSION = "EXT_lights_image_based"
FACE_SUFFIXES = ("px", "nx", "py", "ny", "pz", "nz")
ASSET = {"version": "2.0", "generator": "shgen"}


@dataclass(frozen=True)
class GltfLight:
    """The light's entry (its specularImages index `images` in order) and its PNGs, mip by mip,
    each mip's six faces in the extension's order."""

    light: dict
    pngs: tuple[bytes, ...]
    size: int

    def document(self, uris: list[str], scene: bool = False) -> dict:
        """A glTF document of the light (and, with `scene`, a scene that uses it)."""
        document: dict = {"asset": dict(ASSET), "extensionsUsed": [EXTENSION]}
        if scene:
            document["scene"] = 0
            document["scenes"] = [{"name": "shgen", "extensions": {EXTENSION: {"light": 0}}}]
        document["extensions"] = {EXTENSION: {"lights": [self.light]}}
        document["images"] = [{"uri": uri, "mimeType": "image/png"} for uri in uris]
        return document

    def embedded_uris(self) -> list[str]:
        return ["data:image/png;base64," + base64.b64encode(data).decode("ascii") for data in self.pngs]


def gltf_light(
    environment: EnvironmentMap,
    coefficients: CoefficientSet,
    size: int,
    handedness: str,
    rotation: Rotation | None = None,
) -> GltfLight:
    """The light of this map (turned by `rotation`, as its coefficients already are)."""
    profile = PROFILES["gltf"]
    assert isinstance(profile, GltfProfile)
    mips = specular_cube(environment, size, profile.stored_frame(handedness), rotation)
    clipped = sum(rgbd.clipped(mip) for mip in mips)
    if clipped:
        brightest = max(float(np.max(mip)) for mip in mips)
        note(
            f"{clipped} texels of the specular cube are brighter than RGBD keeps ({rgbd.RGBD_RANGE:g}; the"
            f" brightest is {brightest:.4g}) and are clipped to it"
        )
    pngs = tuple(rgbd.png(rgbd.encoded(face[::-1])) for mip in mips for face in mip)
    images = np.arange(len(pngs)).reshape(len(mips), 6).tolist()
    light = {**profile.light(coefficients, handedness), "specularImageSize": size, "specularImages": images}
    return GltfLight(light, pngs, size)


def text_of(document: dict) -> str:
    return json.dumps(document, indent=2) + "\n"


def light_files(light: GltfLight, target: Path | None, embedded: bool) -> tuple[str, list[tuple[Path, str | bytes]]]:
    """The light file's text and every file to write: the light file at `target` (if any) and,
    unless `embedded` (or there is no target), its PNGs beside it."""
    if target is None or embedded:
        text = text_of(light.document(light.embedded_uris()))
        return text, ([(target, text)] if target is not None else [])
    names = image_names(target.stem, light.size)
    text = text_of(light.document([quote(name) for name in names]))
    files: list[tuple[Path, str | bytes]] = [(target, text)]
    files.extend((target.with_name(name), data) for name, data in zip(names, light.pngs, strict=True))
    return text, files


def scene_text(light: GltfLight) -> str:
    """A self-contained .gltf: the light, its images as data URIs, one scene that uses it."""
    return text_of(light.document(light.embedded_uris(), scene=True))


def image_names(stem: str, size: int) -> list[str]:
    """File names of the PNGs a light file named `stem` + its extension writes beside itself,
    mip by mip, known before any work."""
    return [f"{stem}-specular-{mip}-{face}.png" for mip in range(len(mip_sizes(size))) for face in FACE_SUFFIXES]
