"""Engine profiles: shgen's coefficients as an engine stores them, for the image the user gives
that engine, and back (docs/profiles.md says, per profile, its basis signs, scale, meaning and
frame per input kind, and where each comes from).

three.js (`SphericalHarmonics3`, `LightProbe`, `LightProbeGenerator`): shgen's basis and order,
no Condon-Shortley phase, raw radiance coefficients (irradiance by `getIrradianceAt`). An
equirect texture uses shgen's own mapping; a `CubeTexture` made from the same six files is
sampled by three's renderer, and read by its probe generator, at (-x, y, z): the texel shgen
puts at d is three's Mx d, so the coefficients three needs are those of the mirrored map.
"""

from __future__ import annotations

import hashlib
import json
import math
import uuid
from dataclasses import dataclass

import numpy as np

from shgen.coefficients import CoefficientSet, SourceFile
from shgen.errors import ShgenError
from shgen.frames import transformed

MIRROR_X = ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
CUBE_LAYOUTS = ("faces", "hcross", "vcross", "hstrip", "vstrip")


def texture_kind(coefficients: CoefficientSet) -> str:
    """How the engine is given the map: an equirect texture, or a cube texture of six faces."""
    layout = coefficients.details.get("layout")
    if layout == "equirect":
        return "equirect"
    if layout in CUBE_LAYOUTS:
        return "cube"
    texture = coefficients.details.get("texture")
    if texture in ("equirect", "cube"):
        return str(texture)
    raise ShgenError(
        "the coefficients do not say whether the engine gets an equirect or a cube texture;"
        " export from the image itself"
    )


@dataclass(frozen=True)
class ThreeProfile:
    name: str = "three"
    order: int = 3

    def engine_coefficients(self, coefficients: CoefficientSet) -> np.ndarray:
        """(9, 3): the radiance coefficients of the world three.js shows for this map."""
        values = coefficients.truncated(self.order).values
        return transformed(values, MIRROR_X) if texture_kind(coefficients) == "cube" else values

    def export_text(self, coefficients: CoefficientSet) -> str:
        """A LightProbe as three's ObjectLoader reads it; its `sh` is SphericalHarmonics3.toArray()."""
        array = [float(v) for v in self.engine_coefficients(coefficients).reshape(-1)]
        kind = texture_kind(coefficients)
        digest = hashlib.sha256(json.dumps(array).encode("ascii")).hexdigest()
        document = {
            "metadata": {"version": 4.7, "type": "Object", "generator": "shgen"},
            "object": {
                "uuid": str(uuid.UUID(digest[:32])),  # from the numbers: the same file every time
                "type": "LightProbe",
                "name": "shgen",
                "layers": 1,
                "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
                "up": [0, 1, 0],
                "color": 16777215,
                "intensity": 1,
                "sh": array,
                "userData": {"shgen": {"texture": kind, "sources": [s.path for s in coefficients.sources]}},
            },
        }
        return json.dumps(document, indent=2) + "\n"

    def import_set(self, document: object, where: str, texture: str | None) -> CoefficientSet:
        """Radiance coefficients in shgen's frame from a LightProbe JSON or a bare 27-float array."""
        array = document
        stored_kind = None
        if isinstance(document, dict):
            probe = document.get("object", document)
            array = probe.get("sh") if isinstance(probe, dict) else None
            user = probe.get("userData", {}) if isinstance(probe, dict) else {}
            stored_kind = user.get("shgen", {}).get("texture") if isinstance(user, dict) else None
        if (
            not isinstance(array, list)
            or len(array) != 27
            or not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in array)
        ):
            raise ShgenError(f"{where}: a three.js probe is 27 finite numbers (SphericalHarmonics3.toArray())")
        kind = texture or stored_kind or "equirect"
        values = np.array(array, dtype=np.float64).reshape(9, 3)
        if kind == "cube":
            values = transformed(values, MIRROR_X)  # the mirror is its own inverse
        return CoefficientSet(3, values, (SourceFile(where, ""),), {"layout": "coefficients", "texture": kind})


PROFILES = {"three": ThreeProfile()}
PROFILE_NAMES = tuple(PROFILES)
