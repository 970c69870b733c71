"""The Python API, which the command line itself uses: the same commands, the same typed
options, the same checks. Options are keyword arguments named as on the command line
(`max_error=0.02` or, through a dict, `"max-error": 0.02`), or a typed options value; every
failure raises ShgenError carrying the one-line message the CLI prints.

    import shgen
    coefficients = shgen.bake("forest.exr", order=3)
    glsl = shgen.emit(coefficients, lang="glsl-es", precision="medium")
    shgen.emit("forest.exr", lang="hlsl", output="forest.hlsl")   # writes it, with its banner
    assert shgen.validate("forest.hlsl").ok
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from shgen.atomic import Output, check_outputs, write_files
from shgen.coefficients import CoefficientSet, SourceFile, coefficient_file_text
from shgen.errors import ShgenError
from shgen.inputs import load_coefficients
from shgen.lights import Light
from shgen.options import DEFAULT_NAMES, BakeOptions
from shgen.optionset import OptionSet

if TYPE_CHECKING:
    from shgen.commands.emit import EmitOptions
    from shgen.commands.preview import PreviewOptions
    from shgen.commands.profiles import ExportOptions, ImportOptions
    from shgen.commands.tradeoff import TradeoffOptions, TradeoffResult
    from shgen.commands.validate import Outcome

# Each command's modules are imported when it is first used: a bake never loads the printers,
# the toolchain or matplotlib.

__all__ = ["BakeOptions", "Coefficients", "EmitOptions", "Light", "Outcome", "ShgenError"]
__all__ += ["TradeoffOptions", "TradeoffResult"]
__all__ += ["bake", "build", "check", "emit", "export", "import_coefficients", "tradeoff"]
__all__ += ["validate", "validate_all"]

Options = TypeVar("Options", bound=OptionSet)
PathLike = str | os.PathLike[str]


@dataclass(frozen=True)
class Coefficients:
    """Radiance coefficients L_lm of docs/conventions.md: `coefficients` is float64, shape
    (order * order, 3), rows in the order l(l+1)+m; `sources` are the files they came from;
    `lights` the compact lights taken out of the map before it was projected (`lights=`)."""

    order: int
    coefficients: np.ndarray
    sources: tuple[SourceFile, ...] = ()
    lights: tuple[Light, ...] = ()

    @classmethod
    def from_array(cls, values: object) -> Coefficients:
        array = np.array(values, dtype=np.float64)
        order = math.isqrt(len(array)) if array.ndim == 2 else 0
        if array.ndim != 2 or array.shape[1] != 3 or order * order != len(array) or order < 1:
            raise ShgenError(f"coefficients must be an (N*N, 3) array, got shape {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ShgenError("coefficients must be finite")
        return cls(order, array)

    def as_set(self) -> CoefficientSet:
        return CoefficientSet(self.order, self.coefficients, self.sources, lights=self.lights)


def _inputs(inputs: PathLike | Sequence[PathLike]) -> list[str]:
    if isinstance(inputs, str | os.PathLike):
        return [os.fspath(inputs)]
    return [os.fspath(item) for item in inputs]


def _options(kind: type[Options], given: Options | None, settings: Mapping[str, object], where: str) -> Options:
    if given is not None:
        if settings:
            raise ShgenError(f"{where}: give either options= or keyword options, not both")
        return given
    return kind.from_values(kind.read_settings(settings, where))


def bake(
    inputs: PathLike | Sequence[PathLike],
    *,
    output: PathLike | None = None,
    options: BakeOptions | None = None,
    **settings: object,
) -> Coefficients:
    """Project an image (or six faces) onto SH; with `output`, also write the coefficient file."""
    paths = _inputs(inputs)
    chosen = _options(BakeOptions, options, settings, "shgen.bake")
    if output is not None:
        check_outputs([Output(Path(output), "-o", (".json",))], paths)
    loaded = load_coefficients(paths, chosen.order, chosen.image)
    if output is not None:
        write_files([(Path(output), coefficient_file_text(loaded))])
    return Coefficients(loaded.order, np.array(loaded.values), loaded.sources, loaded.lights)


def emit(
    inputs: PathLike | Sequence[PathLike] | Coefficients,
    *,
    output: PathLike | None = None,
    options: EmitOptions | None = None,
    **settings: object,
) -> str:
    """The snippet text for `lang`; with `output`, also write it (and the packed constants).

    From image or coefficient files, the banner's regenerate command reproduces the snippet.
    From a Coefficients value, the banner names the files it was baked from, if any."""
    from shgen.commands.emit import EmitOptions, emit_files, planned_outputs
    from shgen.languages import LANGUAGES

    chosen = _options(EmitOptions, options, settings, "shgen.emit")
    if chosen.lang is None:
        raise ShgenError(f"shgen.emit: lang is required (one of {', '.join(LANGUAGES)})")
    given = None
    if isinstance(inputs, Coefficients):
        given = inputs.as_set()
        paths = [source.path for source in inputs.sources]
    else:
        paths = _inputs(inputs)
    name = chosen.name or DEFAULT_NAMES[chosen.quantity]
    target = os.fspath(output) if output is not None else name + LANGUAGES[chosen.lang].extensions[0]
    if output is not None:
        check_outputs(planned_outputs(target, chosen), paths)
    if given is not None and chosen.max_error is not None and not paths:
        raise ShgenError("shgen.emit: max_error measures against the texels, which a bare array has none of")
    emitted = emit_files(paths, target, chosen, given)
    if output is not None:
        write_files(emitted.files())
    return emitted.snippet


def export(
    inputs: PathLike | Sequence[PathLike],
    *,
    output: PathLike | None = None,
    options: ExportOptions | None = None,
    **settings: object,
) -> str:
    """The coefficients as `profile`'s engine stores them, for these images; with `output`,
    also write them."""
    from shgen.commands.profiles import ExportOptions, export_text
    from shgen.profiles import PROFILES

    paths = _inputs(inputs)
    chosen = _options(ExportOptions, options, settings, "shgen.export")
    if output is not None:
        check_outputs([Output(Path(output), "-o", (PROFILES[str(chosen.profile)].extension,))], paths)
    text = export_text(paths, chosen)
    if output is not None:
        write_files([(Path(output), text)])
    return text


def import_coefficients(
    path: PathLike, *, output: PathLike | None = None, options: ImportOptions | None = None, **settings: object
) -> Coefficients:
    """An engine's file (`profile`) as radiance coefficients in shgen's convention; with
    `output`, also write the coefficient file."""
    from shgen.commands.profiles import ImportOptions, import_set

    chosen = _options(ImportOptions, options, settings, "shgen.import_coefficients")
    if output is not None:
        check_outputs([Output(Path(output), "-o", (".json",))], [os.fspath(path)])
    loaded = import_set(os.fspath(path), chosen)
    if output is not None:
        write_files([(Path(output), coefficient_file_text(loaded))])
    return Coefficients(loaded.order, np.array(loaded.values), loaded.sources, loaded.lights)


def validate(path: PathLike, *, browser: bool = False) -> Outcome:
    """Compile, run and compare one snippet: `.ok`, `.max_deviation`, `.backend`, `.problem`;
    `browser` runs GLSL ES in WebGL2 in headless Chromium."""
    return validate_all([path], browser=browser)[0]


def validate_all(paths: Sequence[PathLike], *, browser: bool = False) -> list[Outcome]:
    from shgen.commands.validate import validate_paths

    return validate_paths([os.fspath(path) for path in paths], browser)


def preview(
    inputs: PathLike | Sequence[PathLike],
    *,
    output: PathLike | None = None,
    options: PreviewOptions | None = None,
    **settings: object,
) -> str:
    """The self-contained HTML page of the map's variants (lit sphere, reference, error); with
    `output`, also write it."""
    from shgen.commands.preview import PreviewOptions, preview_text

    paths = _inputs(inputs)
    chosen = _options(PreviewOptions, options, settings, "shgen.preview")
    if output is not None:
        check_outputs([Output(Path(output), "-o", (".html",))], paths)
    text = preview_text(paths, chosen)
    if output is not None:
        write_files([(Path(output), text)])
    return text


def tradeoff(
    inputs: PathLike | Sequence[PathLike], *, options: TradeoffOptions | None = None, **settings: object
) -> TradeoffResult:
    """Every variant's cost and error on the map (`.variants`, sorted by cost); the options'
    `json` and `plot` paths, when set, are written too."""
    from shgen.commands.tradeoff import TradeoffOptions, measure_tradeoff, tradeoff_files

    paths = _inputs(inputs)
    chosen = _options(TradeoffOptions, options, settings, "shgen.tradeoff")
    planned = [Output(Path(chosen.json), "--json", (".json",))] if chosen.json else []
    planned += [Output(Path(chosen.plot), "--plot", (".png",))] if chosen.plot else []
    check_outputs(planned, paths)
    result = measure_tradeoff(paths, chosen)
    write_files(tradeoff_files(result, chosen))
    return result


def build(config: PathLike | None = None, overrides: Mapping[str, object] | None = None, **settings: object) -> int:
    """`shgen build`: every output of a project config; 0, or 2 when a probe failed. Keyword
    settings: jobs, scheduler, use_cache, output_format, quiet."""
    from shgen.commands.build import run_build

    return run_build(None if config is None else os.fspath(config), dict(overrides or {}), **settings)  # type: ignore[arg-type]


def check(config: PathLike | None = None, overrides: Mapping[str, object] | None = None, **settings: object) -> int:
    """`shgen check`: 0 when every file matches its config, 1 when one drifted, 2 on errors."""
    from shgen.commands.build import run_check

    return run_check(None if config is None else os.fspath(config), dict(overrides or {}), **settings)  # type: ignore[arg-type]


def __getattr__(name: str) -> object:
    """The result and option types, loaded with their commands."""
    if name in ("EmitOptions", "Outcome", "TradeoffOptions", "TradeoffResult"):
        from shgen.commands import emit, tradeoff, validate

        for module in (emit, tradeoff, validate):
            if hasattr(module, name):
                return getattr(module, name)
    raise AttributeError(f"module 'shgen.api' has no attribute {name!r}")
