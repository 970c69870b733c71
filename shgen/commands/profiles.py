"""`shgen export` and `shgen import`: coefficients as an engine stores them (shgen.profiles),
for the image the user gives that engine, and back."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from shgen import cmgen_window, gltf
from shgen.atomic import Output
from shgen.coefficients import CoefficientSet
from shgen.errors import ShgenError
from shgen.inputs import ImageOptions, load_coefficients, load_map
from shgen.optionset import Option, OptionSet, Rule, integer_in, nested, option
from shgen.profiles import GLTF_HANDEDNESS, LAMBERTIAN, PROFILE_NAMES, PROFILES
from shgen.reading import read_text
from shgen.specular import SPECULAR_SIZES

PROFILE = Option("--profile", "the engine whose convention to write", PROFILE_NAMES, required=True)


EXPORT_WINDOWS = ("none", "cmgen")
GLTF_ONLY = ("specular_size", "specular_images", "gltf_scene", "gltf_handedness")


parse_specular_size = integer_in(
    "the specular size",
    SPECULAR_SIZES.__contains__,
    f"must be a power of two from {SPECULAR_SIZES[0]} to {SPECULAR_SIZES[-1]}",
)


@dataclass(frozen=True)
class ExportOptions(OptionSet):
    profile: str | None = option(PROFILE)
    window: str | None = option(
        Option(
            "--window",
            "none: the exact projection; cmgen: Filament cmgen's automatic sinc^4 window, as cmgen windows by"
            " default (default: cmgen for --profile filament, none for the others)",
            EXPORT_WINDOWS,
            metavar="{none,cmgen}",
        )
    )
    specular_size: int = option(
        Option(
            "--specular-size",
            "glTF: the faces of the specular cube's mip 0, a power of two from 32 to 1024; its mips halve down to"
            " 16 x 16, mip k filtered for roughness k / (mips - 1)",
            default=256,
            parse=parse_specular_size,
            metavar="N",
        )
    )
    specular_images: str = option(
        Option(
            "--specular-images",
            "glTF: the specular cube's PNGs as files beside the output (beside) or inside it as data URIs (embedded)",
            ("beside", "embedded"),
            "beside",
        )
    )
    gltf_scene: str | None = option(
        Option(
            "--gltf-scene",
            "glTF: also write a minimal self-contained .gltf (its images inside) whose scene uses the light",
            metavar="FILE",
        )
    )
    gltf_handedness: str = option(
        Option(
            "--gltf-handedness",
            "glTF: the Babylon.js scenes that light a model by the map as it is in glTF's world: both (left- and"
            " right-handed, by a half-turn in the light's rotation) or left (no rotation; a right-handed scene sees"
            " the map turned half a turn about +Y)",
            GLTF_HANDEDNESS,
            "both",
        )
    )
    image: ImageOptions = nested(ImageOptions)

    RULES = (
        Rule(
            ("--window", "--profile"),
            lambda o: (
                None
                if o.chosen_window != "cmgen" or o.profile == "filament"
                else f"--window cmgen is Filament's cmgen window; --profile {o.profile} exports unwindowed"
            ),
        ),
        Rule(
            ("--specular-size", "--specular-images", "--gltf-scene", "--gltf-handedness", "--profile"),
            lambda o: (
                None
                if o.profile == "gltf" or not o.gltf_options_given
                else f"{' '.join(o.gltf_options_given)} applies to --profile gltf only"
            ),
        ),
        Rule(
            ("--lights", "--profile"),
            lambda o: (
                None
                if o.image.lights == 0
                else f"--profile {o.profile} stores SH only: export without --lights, so the lights stay in it"
            ),
        ),
    )

    @property
    def chosen_window(self) -> str:
        return self.window or ("cmgen" if self.profile == "filament" else "none")

    @property
    def gltf_options_given(self) -> list[str]:
        """The glTF-only options set to other than their defaults."""
        return [o.flag for o in self.declared() if o.dest in GLTF_ONLY and getattr(self, o.dest) != o.default]

    def outputs(self, target: Path | None) -> list[Output]:
        """The files besides `target` itself that this export writes: the glTF scene and the
        specular PNGs beside the light file."""
        planned = []
        if self.profile == "gltf" and target is not None and self.specular_images == "beside":
            names = gltf.image_names(target.stem, self.specular_size)
            planned += [Output(target.with_name(name), "the specular image beside -o") for name in names]
        if self.gltf_scene is not None:
            planned.append(Output(Path(self.gltf_scene), "--gltf-scene", (".gltf",)))
        return planned


@dataclass(frozen=True)
class ImportOptions(OptionSet):
    profile: str | None = option(PROFILE)
    texture: str | None = option(
        Option(
            "--texture",
            "what the engine was given, where the file does not say: an equirect or a cube texture",
            ("equirect", "cube"),
            metavar="KIND",
        )
    )


def export_files(
    inputs: list[str], options: ExportOptions, target: Path | None, given: CoefficientSet | None = None
) -> tuple[str, list[tuple[Path, str | bytes]]]:
    """The engine's file's text, and every file to write for it at `target` (none without one)."""
    options.consistent()
    profile = PROFILES[str(options.profile)]
    if given is not None and given.lights:
        raise ShgenError(f"--profile {profile.name} stores SH only: export coefficients without lights")
    if profile.name == "gltf":
        return _gltf_files(inputs, options, target, given)
    if given is not None:
        coefficients = given.truncated(profile.order)
    else:
        coefficients = load_coefficients(inputs, profile.order, options.image)
    if options.chosen_window == "cmgen":
        coefficients = cmgen_windowed(coefficients)
    text = profile.export_text(coefficients)
    return text, ([(target, text)] if target is not None else [])


def _gltf_files(
    inputs: list[str], options: ExportOptions, target: Path | None, given: CoefficientSet | None
) -> tuple[str, list[tuple[Path, str | bytes]]]:
    if given is not None:
        raise ShgenError("--profile gltf bakes a specular cube from the texels: export from the image files")
    coefficients, environment = load_map(inputs, 3, options.image)
    light = gltf.gltf_light(
        environment, coefficients, options.specular_size, options.gltf_handedness, options.image.rotate
    )
    text, files = gltf.light_files(light, target, options.specular_images == "embedded")
    if options.gltf_scene is not None:
        files.append((Path(options.gltf_scene), gltf.scene_text(light)))
    return text, files


def cmgen_windowed(coefficients: CoefficientSet) -> CoefficientSet:
    """The coefficients as cmgen's default windows them: its cut-off searched on the irradiance
    of the world Filament shows (a band factor, so the same in every frame), every band scaled."""
    profile = PROFILES["filament"]
    irradiance = profile.engine_values(coefficients) * LAMBERTIAN[:, None]
    window = cmgen_window.factors(cmgen_window.cutoff(irradiance)).astype(np.float64)
    return replace(coefficients, values=coefficients.values * window[:, None])


def import_set(path: str, options: ImportOptions) -> CoefficientSet:
    profile = PROFILES[str(options.profile)]
    text = read_text(path, what="engine file")
    return profile.import_set(profile.parse(text, path), path, options.texture)
