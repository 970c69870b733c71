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
from typing import ClassVar

import numpy as np

from shgen.coefficients import CoefficientSet, SourceFile, finite_numbers, finite_set, texture_of
from shgen.errors import ShgenError
from shgen.frames import in_frame, matrix_key, out_of_frame, transformed


def texture_kind(coefficients: CoefficientSet) -> str:
    """How the engine is given the map: an equirect texture, or a cube texture of six faces."""
    kind = texture_of(coefficients.details)
    if kind is None:
        raise ShgenError(
            "the coefficients do not say whether the engine gets an equirect or a cube texture;"
            " export from the image itself"
        )
    return kind


def nine_rows(rows: object) -> bool:
    """Whether a JSON value is nine [r, g, b] rows of finite numbers."""
    return isinstance(rows, list) and len(rows) == 9 and all(finite_numbers(row, 3) for row in rows)


class EngineProfile:
    """What every profile shares: the world its engine shows each kind of texture in
    (`frames`, texture kind to a frame of shgen.frames), and what a file that does not say
    was given (`default_texture`)."""

    frames: ClassVar[dict[str, str]]
    default_texture: ClassVar[str]
    order = 3

    def frame(self, coefficients: CoefficientSet) -> str:
        """The world the engine shows this map in."""
        return self.frames[texture_kind(coefficients)]

    def engine_values(self, coefficients: CoefficientSet) -> np.ndarray:
        """(9, 3): the radiance coefficients of the world the engine shows for this map."""
        return in_frame(coefficients.truncated(self.order).values, self.frame(coefficients))

    def imported(self, engine: np.ndarray, where: str, texture: str | None, stored: object = None) -> CoefficientSet:
        """Radiance coefficients of the engine's world taken back to shgen's, for the texture
        asked for (`--texture`), else the one the file records, else the profile's default."""
        kind = texture or (str(stored) if stored in ("equirect", "cube") else self.default_texture)
        values = finite_set(out_of_frame(finite_set(engine, where), self.frames[kind]), where)
        return CoefficientSet(3, values, (SourceFile(where, ""),), {"layout": "coefficients", "texture": kind})


class JsonFile(EngineProfile):
    """A profile whose files are JSON."""

    extension = ".json"

    def parse(self, text: str, where: str) -> object:
        try:
            return json.loads(text)
        except json.JSONDecodeError as error:
            raise ShgenError(f"{where}: not valid JSON: {error.msg} at line {error.lineno}") from None


@dataclass(frozen=True)
class ThreeProfile(JsonFile):
    name: str = "three"
    frames: ClassVar[dict[str, str]] = {"equirect": "gl", "cube": "three-cube"}
    default_texture: ClassVar[str] = "equirect"

    def export_text(self, coefficients: CoefficientSet) -> str:
        """A LightProbe as three's ObjectLoader reads it; its `sh` is SphericalHarmonics3.toArray()."""
        array = [float(v) for v in self.engine_values(coefficients).reshape(-1)]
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
            user = probe.get("userData") if isinstance(probe, dict) else None
            ours = user.get("shgen") if isinstance(user, dict) else None
            stored_kind = ours.get("texture") if isinstance(ours, dict) else None
        if not finite_numbers(array, 27):
            raise ShgenError(f"{where}: a three.js probe is 27 finite numbers (SphericalHarmonics3.toArray())")
        return self.imported(np.array(array, dtype=np.float64).reshape(9, 3), where, texture, stored_kind)


# Babylon's basis carries the Condon-Shortley phase (-1)^m: l1_1, l11, l2_1 and l21 change sign.
BABYLON_SIGNS = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0])
LAMBERTIAN = np.array([1.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.25, 0.25, 0.25, 0.25, 0.25])  # A_l / pi
K0 = 1.0 / math.sqrt(4.0 * math.pi)
K1 = math.sqrt(3.0 / (4.0 * math.pi))
K2 = math.sqrt(15.0 / (4.0 * math.pi))  # xy, yz, zx
K20 = math.sqrt(5.0 / (16.0 * math.pi))  # 3 z^2 - 1
K22 = math.sqrt(15.0 / (16.0 * math.pi))  # x^2 - y^2
BABYLON_HARMONICS = ("l00", "l1_1", "l10", "l11", "l2_2", "l2_1", "l20", "l21", "l22")
BABYLON_POLYNOMIAL = ("x", "y", "z", "xx", "yy", "zz", "yz", "zx", "xy")  # SphericalPolynomial.FromArray's order


def babylon_polynomial(radiance: np.ndarray) -> dict[str, np.ndarray]:
    """E / pi as Babylon's SphericalPolynomial (x, y, z, xx, ..., evaluated on the unit sphere),
    from shgen's radiance coefficients: the constant in xx, yy and zz alike, 3 z^2 - 1 as
    2 z^2 - x^2 - y^2, as Babylon's own updateFromHarmonics arranges it."""
    c = radiance * LAMBERTIAN[:, None]
    constant, zonal, sectoral = K0 * c[0], K20 * c[6], K22 * c[8]
    return {
        "x": K1 * c[3],
        "y": K1 * c[1],
        "z": K1 * c[2],
        "xx": constant - zonal + sectoral,
        "yy": constant - zonal - sectoral,
        "zz": constant + 2.0 * zonal,
        "yz": K2 * c[5],
        "zx": K2 * c[7],
        "xy": K2 * c[4],
    }


@dataclass(frozen=True)
class BabylonProfile(JsonFile):
    """Babylon.js (`CubeMapToSphericalPolynomialTools`, `SphericalHarmonics`,
    `SphericalPolynomial`): the GL face table (shgen's), the Condon-Shortley phase, and
    harmonics stored pre-convolved as Lambertian radiance, A_l / pi times the coefficient, so
    that its shader's sum of pre-scaled harmonics returns E / pi. An equirect given to
    HDRCubeTexture is first resampled into faces by PanoramaToCubeMapTools, which puts shgen's
    texel at d in Babylon's (d.z, d.y, d.x)."""

    name: str = "babylon"
    frames: ClassVar[dict[str, str]] = {"equirect": "babylon-equirect", "cube": "gl"}
    default_texture: ClassVar[str] = "cube"

    def export_text(self, coefficients: CoefficientSet) -> str:
        """SphericalHarmonics.FromArray's and SphericalPolynomial.FromArray's arrays, and the
        same by name."""
        radiance = self.engine_values(coefficients)
        harmonics = radiance * (LAMBERTIAN * BABYLON_SIGNS)[:, None]
        polynomial = babylon_polynomial(radiance)
        rows = [[float(v) for v in row] for row in harmonics]
        terms = [[float(v) for v in polynomial[name]] for name in BABYLON_POLYNOMIAL]
        document = {
            "generator": "shgen",
            "texture": texture_kind(coefficients),
            "harmonics": rows,
            "polynomial": terms,
            "harmonicsByName": dict(zip(BABYLON_HARMONICS, rows, strict=True)),
            "polynomialByName": dict(zip(BABYLON_POLYNOMIAL, terms, strict=True)),
        }
        return json.dumps(document, indent=2) + "\n"

    def import_set(self, document: object, where: str, texture: str | None) -> CoefficientSet:
        rows = document.get("harmonics") if isinstance(document, dict) else document
        if not nine_rows(rows):
            raise ShgenError(f"{where}: Babylon harmonics are nine [r, g, b] rows, l00 .. l22")
        stored = document.get("texture") if isinstance(document, dict) else None
        engine = np.array(rows, dtype=np.float64) / (LAMBERTIAN * BABYLON_SIGNS)[:, None]
        return self.imported(engine, where, texture, stored)


# A radiance coefficient times its basis constant and A_l / pi is the coefficient of its term of
# E / pi written as a polynomial, 1, y, z, x, xy, yz, 3 z^2 - 1, zx, x^2 - y^2 (the constants of
# Sloan's "Stupid SH Tricks" SetSHEMapConstants). Unity's SphericalHarmonicsL2 and Filament's
# pre-scaled sh.txt both store these, so that ShadeSH9 and Irradiance_SphericalHarmonics are sums.
POLYNOMIAL_SCALE = np.array([K0, K1, K1, K1, K2, K2, K20, K2, K22]) * LAMBERTIAN
UNITY_CONSTANTS = ("unity_SHAr", "unity_SHAg", "unity_SHAb", "unity_SHBr", "unity_SHBg", "unity_SHBb", "unity_SHC")


@dataclass(frozen=True)
class UnityProfile(JsonFile):
    """Unity (built-in pipeline's ShadeSH9 in UnityCG.cginc, `SphericalHarmonicsL2`): for the
    image used as Unity's panoramic skybox, whose mapping u = 0.5 - atan2(z, x) / 2 pi puts
    shgen's direction (x, y, z) at Unity's (x, y, -z); for faces made into a Unity cubemap,
    whose face table is the GL one in Unity's axes, at Unity's (x, y, z)."""

    name: str = "unity"
    frames: ClassVar[dict[str, str]] = {"equirect": "unity", "cube": "unity-cube"}
    default_texture: ClassVar[str] = "equirect"

    def export_text(self, coefficients: CoefficientSet) -> str:
        """The seven shader constants and the 27 floats of SphericalHarmonicsL2 (r0..r8, g0..g8, b0..b8)."""
        sh = self.engine_values(coefficients) * POLYNOMIAL_SCALE[:, None]  # sh[rgb, i], coefficient-major
        constants = {}
        for channel, suffix in enumerate("rgb"):
            c = sh[:, channel]
            constants[f"unity_SHA{suffix}"] = [c[3], c[1], c[2], c[0] - c[6]]
            constants[f"unity_SHB{suffix}"] = [c[4], c[5], 3.0 * c[6], c[7]]
        constants["unity_SHC"] = [sh[8, 0], sh[8, 1], sh[8, 2], 1.0]
        document = {
            "generator": "shgen",
            "texture": texture_kind(coefficients),
            **{name: [float(v) for v in constants[name]] for name in UNITY_CONSTANTS},
            "SphericalHarmonicsL2": [float(v) for v in sh.T.reshape(-1)],
        }
        return json.dumps(document, indent=2) + "\n"

    def import_set(self, document: object, where: str, texture: str | None) -> CoefficientSet:
        values = document.get("SphericalHarmonicsL2") if isinstance(document, dict) else document
        if not finite_numbers(values, 27):
            raise ShgenError(f"{where}: Unity's SphericalHarmonicsL2 is 27 finite numbers, r0..r8, g0..g8, b0..b8")
        stored = document.get("texture") if isinstance(document, dict) else None
        engine = np.array(values, dtype=np.float64).reshape(3, 9).T / POLYNOMIAL_SCALE[:, None]
        return self.imported(engine, where, texture, stored)


FILAMENT_NAMES = ("L00", "L1-1", "L10", "L11", "L2-2", "L2-1", "L20", "L21", "L22")


@dataclass(frozen=True)
class FilamentProfile(EngineProfile):
    """Filament (cmgen's `--sh-shader` sh.txt, read by `IndirectLight::Builder::irradiance` and
    evaluated by `Irradiance_SphericalHarmonics` in the shaders): nine pre-scaled RGB terms of
    E / pi, for the image given to cmgen, whose faces cmgen mirrors in x by default."""

    name: str = "filament"
    extension = ".txt"
    frames: ClassVar[dict[str, str]] = {"equirect": "filament-equirect", "cube": "filament-cube"}
    default_texture: ClassVar[str] = "equirect"

    def export_text(self, coefficients: CoefficientSet) -> str:
        """sh.txt exactly as cmgen writes it: `(r, g, b); // Llm, irradiance, pre-scaled base`;
        iblSH[0..8], the factors of 1, y, z, x, xy, yz, 3 z^2 - 1, zx, x^2 - y^2."""
        terms = self.engine_values(coefficients) * POLYNOMIAL_SCALE[:, None]
        lines = []
        for name, (r, g, b) in zip(FILAMENT_NAMES, terms, strict=True):
            lines.append(f"({r:18.15f}, {g:18.15f}, {b:18.15f}); // {name}, irradiance, pre-scaled base\n")
        return "".join(lines)

    def parse(self, text: str, where: str) -> object:
        """The nine (r, g, b) of an sh.txt, each line read up to its closing parenthesis (the
        rest is cmgen's comment); None where a line is not one."""
        rows = []
        for line in text.splitlines():
            inside = line.strip()
            if not inside:
                continue
            if not inside.startswith("(") or ")" not in inside:
                return None
            try:
                rows.append([float(part) for part in inside[1 : inside.index(")")].split(",")])
            except ValueError:
                return None
        return rows

    def import_set(self, document: object, where: str, texture: str | None) -> CoefficientSet:
        if not nine_rows(document):
            raise ShgenError(f"{where}: Filament's sh.txt is nine lines (r, g, b); L00 .. L22")
        return self.imported(np.array(document, dtype=np.float64) / POLYNOMIAL_SCALE[:, None], where, texture)


GLTF_HANDEDNESS = ("both", "left")
# Babylon.js's glTF loader samples an EXT_lights_image_based light, for a model whose glTF normal
# is n, at R(q)^T (-x, y, z) in its default left-handed scene (the root node mirrors x; the loader
# inverts the light's rotation q) and at R(q) n with z negated in a right-handed one (the shader's
# REFLECTIONMAP_OPPOSITEZ). With q a half-turn about (1, 0, 1) / sqrt 2 both are (z, -y, -x), so
# what the light holds at s is shgen's direction (-s.z, -s.y, s.x); without a rotation, the
# left-handed scene's (-x, y, z) alone. The rotation for each (x, y, z, w); the half-turn's four
# components lie in the schema's [0, 1].
GLTF_ROTATIONS = {"both": (math.sqrt(0.5), 0.0, math.sqrt(0.5), 0.0), "left": (0.0, 0.0, 0.0, 1.0)}
MIRROR_X = np.diag([-1.0, 1.0, 1.0])


def quaternion_matrix(quaternion: tuple[float, ...]) -> np.ndarray:
    """R(q) of a unit quaternion (x, y, z, w), acting on column vectors: the rotation Babylon's
    Matrix.FromQuaternionToRef builds and Vector3.TransformNormal (or the shader's
    reflectionMatrix * v) applies; entries within 1e-12 of a whole number are made whole."""
    x, y, z, w = quaternion
    matrix = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    whole = np.round(matrix)
    return np.where(np.abs(matrix - whole) < 1e-12, whole, matrix)


def babylon_lookup(quaternion: tuple[float, ...]) -> np.ndarray:
    """Where Babylon's glTF loader, in its default left-handed scene, samples the light for a
    model whose glTF normal is n: R(q)^T (-x, y, z) (the root node's mirror, then the inverse
    of the light's rotation, as the loader sets it)."""
    return quaternion_matrix(quaternion).T @ MIRROR_X


@dataclass(frozen=True)
class GltfProfile(JsonFile):
    """glTF's EXT_lights_image_based, as Babylon.js's loader of the extension reads it:
    `irradianceCoefficients`, nine [r, g, b] rows of irradiance E_lm = A_l L_lm with the
    Condon-Shortley phase (SphericalHarmonics.FromArray, then convertIrradianceToLambertianRadiance),
    and a prefiltered specular cube (shgen.gltf), both of the cube the loader samples for a
    model's glTF normal n (`babylon_lookup`), so that the model is lit by the map in glTF's world
    (right-handed, +Y up: shgen's). `frames` is that world, for `emit --profile gltf`."""

    name: str = "gltf"
    frames: ClassVar[dict[str, str]] = {"equirect": "gl", "cube": "gl"}
    default_texture: ClassVar[str] = "cube"

    def stored_frame(self, handedness: str) -> np.ndarray:
        """F of the cube the light holds: what it holds at s is shgen's direction F s."""
        return babylon_lookup(GLTF_ROTATIONS[handedness]).T

    def light(self, coefficients: CoefficientSet, handedness: str) -> dict:
        """The light's entry without its specular images: name, intensity, rotation and the
        irradiance of the cube it holds."""
        held = transformed(coefficients.truncated(3).values, matrix_key(self.stored_frame(handedness)), transpose=True)
        irradiance = held * (math.pi * LAMBERTIAN * BABYLON_SIGNS)[:, None]
        return {
            "name": "shgen",
            "intensity": 1.0,
            "rotation": list(GLTF_ROTATIONS[handedness]),
            "irradianceCoefficients": [[float(v) for v in row] for row in irradiance],
        }

    def export_text(self, coefficients: CoefficientSet) -> str:
        raise ShgenError("--profile gltf writes a specular cube too: it is exported by shgen.gltf")

    def import_set(self, document: object, where: str, texture: str | None) -> CoefficientSet:
        """The irradiance Babylon's loader lights a model with, at its glTF normals, in its
        default left-handed scene: the light's coefficients times its intensity, sampled at
        `babylon_lookup` of its rotation."""
        rows, intensity, rotation = document, 1.0, (0.0, 0.0, 0.0, 1.0)
        if isinstance(document, dict):
            light = document
            for key in ("extensions", "EXT_lights_image_based", "lights"):
                light = light.get(key) if isinstance(light, dict) else None
            if isinstance(light, list) and len(light) == 1:
                light = light[0]
            holder = light if isinstance(light, dict) else document
            rows = holder.get("irradianceCoefficients")
            intensity, rotation = _gltf_intensity(holder, where), _gltf_rotation(holder, where)
        if not nine_rows(rows):
            raise ShgenError(f"{where}: EXT_lights_image_based irradianceCoefficients are nine [r, g, b] rows")
        irradiance = finite_set(np.array(rows, dtype=np.float64) * intensity, where)
        held = irradiance / (math.pi * LAMBERTIAN * BABYLON_SIGNS)[:, None]
        lit = transformed(held, matrix_key(babylon_lookup(rotation)), transpose=True)
        return self.imported(lit, where, texture)


GLTF_INTENSITY_MOST = 1e6


def _gltf_intensity(light: dict, where: str) -> float:
    """The light's `intensity`: a factor on its irradiance, 1 by default."""
    intensity = light.get("intensity", 1.0)
    if (
        isinstance(intensity, bool)
        or not isinstance(intensity, int | float)
        or not 0 <= intensity <= GLTF_INTENSITY_MOST
    ):
        raise ShgenError(f"{where}: the light's 'intensity' must be a number from 0 to {GLTF_INTENSITY_MOST:g}")
    return float(intensity)


def _gltf_rotation(light: dict, where: str) -> tuple[float, float, float, float]:
    """The light's `rotation`, a unit quaternion [x, y, z, w] ([0, 0, 0, 1] by default),
    normalised; one further than 1e-3 from unit length is refused, not guessed at."""
    rotation = light.get("rotation", [0.0, 0.0, 0.0, 1.0])
    if not finite_numbers(rotation, 4):
        raise ShgenError(f"{where}: the light's 'rotation' must be a quaternion [x, y, z, w] of four numbers")
    length = math.sqrt(sum(v * v for v in rotation))
    if abs(length - 1.0) > 1e-3:
        raise ShgenError(f"{where}: the light's 'rotation' is not a unit quaternion (its length is {length:.6g})")
    x, y, z, w = (float(v) / length for v in rotation)
    return x, y, z, w


PROFILES = {
    "three": ThreeProfile(),
    "babylon": BabylonProfile(),
    "unity": UnityProfile(),
    "filament": FilamentProfile(),
    "gltf": GltfProfile(),
}
PROFILE_NAMES = tuple(PROFILES)
