"""`shgen export` and `shgen import`: coefficients as an engine stores them (shgen.profiles),
for the image the user gives that engine, and back."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from shgen import cmgen_window
from shgen.coefficients import CoefficientSet, coefficient_file_text
from shgen.errors import ShgenError
from shgen.inputs import ImageOptions, load_coefficients
from shgen.optionset import Option, OptionSet, nested, option
from shgen.profiles import LAMBERTIAN, PROFILE_NAMES, PROFILES
from shgen.reading import read_text

PROFILE = Option("--profile", "the engine whose convention to write", PROFILE_NAMES, required=True)


EXPORT_WINDOWS = ("none", "cmgen")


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
    image: ImageOptions = nested(ImageOptions)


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


def export_text(inputs: list[str], options: ExportOptions, given: CoefficientSet | None = None) -> str:
    """The engine's file for these inputs, or for coefficients `given` already (the API's)."""
    profile = PROFILES[str(options.profile)]
    window = options.window or ("cmgen" if profile.name == "filament" else "none")
    if window == "cmgen" and profile.name != "filament":
        raise ShgenError(f"--window cmgen is Filament's cmgen window; --profile {profile.name} exports unwindowed")
    if options.image.lights != 0 or (given is not None and given.lights):
        raise ShgenError(f"--profile {profile.name} stores SH only: export without --lights, so the lights stay in it")
    if given is not None:
        coefficients = given.truncated(profile.order)
    else:
        coefficients = load_coefficients(inputs, profile.order, options.image)
    if window == "cmgen":
        coefficients = cmgen_windowed(coefficients)
    return profile.export_text(coefficients)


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


def import_text(path: str, options: ImportOptions) -> str:
    return coefficient_file_text(import_set(path, options))
