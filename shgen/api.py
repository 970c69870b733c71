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
from shgen.basis import MAX_ORDER
from shgen.coefficients import VALUE_MOST, CoefficientSet, SourceFile, coefficient_file_text
from shgen.errors import ShgenError
from shgen.inputs import load_coefficients
from shgen.lights import MOST, Light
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

    def __post_init__(self) -> None:
        """Every field checked, since anyone may build one: ShgenError says what is off."""
        order, values = self.order, self.coefficients
        if isinstance(order, bool) or not isinstance(order, int) or not 1 <= order <= MAX_ORDER:
            raise ShgenError(f"Coefficients: order must be a whole number from 1 to {MAX_ORDER}, got {order!r}")
        array = _coefficient_array(values)
        if array.shape != (order * order, 3):
            raise ShgenError(f"Coefficients: order {order} needs an ({order * order}, 3) array, got {array.shape}")
        if not isinstance(self.sources, tuple) or not all(isinstance(s, SourceFile) for s in self.sources):
            raise ShgenError("Coefficients: sources must be a tuple of SourceFile")
        if not isinstance(self.lights, tuple | list) or len(self.lights) > MOST:
            raise ShgenError(f"Coefficients: lights must be a tuple of at most {MOST} shgen.Light")
        lights = []
        for index, light in enumerate(self.lights):
            if not isinstance(light, Light):
                raise ShgenError(f"Coefficients: light {index} must be a shgen.Light, got {type(light).__name__}")
            try:
                lights.append(Light.checked(light.direction, light.irradiance, light.angular_radius))
            except ValueError as error:
                raise ShgenError(f"Coefficients: light {index}: {error}") from None
        object.__setattr__(self, "coefficients", array)
        object.__setattr__(self, "lights", tuple(lights))

    @classmethod
    def from_array(cls, values: object) -> Coefficients:
        array = _coefficient_array(values)
        order = math.isqrt(len(array))
        if order * order != len(array) or order < 1:
            raise ShgenError(f"coefficients must be an (N*N, 3) array, got shape {array.shape}")
        return cls(order, array)

    def as_set(self) -> CoefficientSet:
        return CoefficientSet(self.order, self.coefficients, self.sources, lights=self.lights)


def _coefficient_array(values: object) -> np.ndarray:
    """An (N, 3) float64 array of finite values, from anything array-like, or ShgenError."""
    if isinstance(values, str | bytes) or np.iscomplexobj(values):
        raise ShgenError("coefficients must be an (N*N, 3) array of real numbers")
    try:
        array = np.array(values, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise ShgenError("coefficients must be an (N*N, 3) array of numbers") from None
    if array.ndim != 2 or array.shape[1] != 3 or not 1 <= len(array) <= MAX_ORDER * MAX_ORDER:
        raise ShgenError(f"coefficients must be an (N*N, 3) array, got shape {array.shape}")
    if not np.all(np.isfinite(array)) or float(np.abs(array).max()) > VALUE_MOST:
        raise ShgenError(f"coefficients must be finite, of magnitude at most {VALUE_MOST:g}")
    return array


def _path(value: object, what: str) -> str:
    """A path given to the API: text or os.PathLike, non-empty, with no NUL byte."""
    if not isinstance(value, str | os.PathLike):
        raise ShgenError(f"{what} must be a path (str or os.PathLike), got {type(value).__name__}")
    path = os.fspath(value)
    if not isinstance(path, str) or not path or "\0" in path:
        raise ShgenError(f"{what} must be a non-empty path of text with no NUL character")
    return path


def _inputs(inputs: object) -> list[str]:
    if isinstance(inputs, str | os.PathLike):
        return [_path(inputs, "the input")]
    if not isinstance(inputs, Sequence) or isinstance(inputs, bytes) or not 1 <= len(inputs) <= 6:
        raise ShgenError("inputs must be a path, or a list of one to six paths (one image, or six cube faces)")
    return [_path(item, "each input") for item in inputs]


def _output(output: object) -> Path | None:
    return None if output is None else Path(_path(output, "output"))


def _options(kind: type[Options], given: Options | None, settings: Mapping[str, object], where: str) -> Options:
    if given is not None and not isinstance(given, kind):
        raise ShgenError(f"{where}: options must be a {kind.__name__}, got {type(given).__name__}")
    if given is not None:
        if settings:
            raise ShgenError(f"{where}: give either options= or keyword options, not both")
        return given.checked(where)
    return kind.from_values(kind.read_settings(settings, where))


def bake(
    inputs: PathLike | Sequence[PathLike],
    *,
    output: PathLike | None = None,
    options: BakeOptions | None = None,
    **settings: object,
) -> Coefficients:
    """Project an image (or six faces) onto SH; with `output`, also write the coefficient file."""
    paths, target = _inputs(inputs), _output(output)
    chosen = _options(BakeOptions, options, settings, "shgen.bake")
    if target is not None:
        check_outputs([Output(target, "-o", (".json",))], paths)
    loaded = load_coefficients(paths, chosen.order, chosen.image)
    if target is not None:
        write_files([(target, coefficient_file_text(loaded))])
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
    if isinstance(inputs, np.ndarray):
        inputs = Coefficients.from_array(inputs)
    if isinstance(inputs, Coefficients):
        given = inputs.as_set()
        paths = [source.path for source in inputs.sources]
    else:
        paths = _inputs(inputs)
    name = chosen.name or DEFAULT_NAMES[chosen.quantity]
    target = _path(output, "output") if output is not None else name + LANGUAGES[chosen.lang].extensions[0]
    if output is not None:
        check_outputs(planned_outputs(target, chosen), paths)
    if given is not None and chosen.max_error is not None and not paths:
        raise ShgenError("shgen.emit: max_error measures against the texels, which a bare array has none of")
    emitted = emit_files(paths, target, chosen, given)
    if output is not None:
        write_files(emitted.files())
    return emitted.snippet


def export(
    inputs: PathLike | Sequence[PathLike] | Coefficients,
    *,
    output: PathLike | None = None,
    options: ExportOptions | None = None,
    **settings: object,
) -> str:
    """The coefficients as `profile`'s engine stores them, for these images; with `output`,
    also write them."""
    from shgen.commands.profiles import ExportOptions, export_files
    from shgen.profiles import PROFILES

    given = inputs.as_set() if isinstance(inputs, Coefficients) else None
    paths = [s.path for s in given.sources] if given is not None else _inputs(inputs)
    target = _output(output)
    chosen = _options(ExportOptions, options, settings, "shgen.export")
    planned = chosen.outputs(target)
    if target is not None:
        planned.insert(0, Output(target, "-o", (PROFILES[str(chosen.profile)].extension,)))
    if planned:
        check_outputs(planned, paths)
    text, files = export_files(paths, chosen, target, given)
    if files:
        write_files(files)
    return text


def import_coefficients(
    path: PathLike, *, output: PathLike | None = None, options: ImportOptions | None = None, **settings: object
) -> Coefficients:
    """An engine's file (`profile`) as radiance coefficients in shgen's convention; with
    `output`, also write the coefficient file."""
    from shgen.commands.profiles import ImportOptions, import_set

    chosen = _options(ImportOptions, options, settings, "shgen.import_coefficients")
    source, target = _path(path, "path"), _output(output)
    if target is not None:
        check_outputs([Output(target, "-o", (".json",))], [source])
    loaded = import_set(source, chosen)
    if target is not None:
        write_files([(target, coefficient_file_text(loaded))])
    return Coefficients(loaded.order, np.array(loaded.values), loaded.sources, loaded.lights)


def validate(path: PathLike, *, browser: bool = False) -> Outcome:
    """Compile, run and compare one snippet: `.ok`, `.max_deviation`, `.backend`, `.problem`;
    `browser` runs GLSL ES in WebGL2 in headless Chromium."""
    return validate_all([path], browser=browser)[0]


def validate_all(paths: Sequence[PathLike], *, browser: bool = False) -> list[Outcome]:
    from shgen.commands.validate import validate_paths

    if isinstance(paths, str | os.PathLike) or not isinstance(paths, Sequence) or not paths:
        raise ShgenError("shgen.validate_all: paths must be a list of snippet paths")
    if not isinstance(browser, bool):
        raise ShgenError("browser must be True or False")
    return validate_paths([_path(path, "each snippet") for path in paths], browser)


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

    paths, target = _inputs(inputs), _output(output)
    chosen = _options(PreviewOptions, options, settings, "shgen.preview")
    if target is not None:
        check_outputs([Output(target, "-o", (".html",))], paths)
    text = preview_text(paths, chosen)
    if target is not None:
        write_files([(target, text)])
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

    return run_build(_config(config), _overrides(overrides), **_settings(settings, _BUILD_SETTINGS, "shgen.build"))  # type: ignore[arg-type]


def check(config: PathLike | None = None, overrides: Mapping[str, object] | None = None, **settings: object) -> int:
    """`shgen check`: 0 when every file matches its config, 1 when one drifted, 2 on errors."""
    from shgen.commands.build import run_check

    return run_check(_config(config), _overrides(overrides), **_settings(settings, ("output_format",), "shgen.check"))  # type: ignore[arg-type]


_BUILD_SETTINGS = ("jobs", "scheduler", "scheduler_timeout", "use_cache", "output_format", "quiet")


def _config(config: object) -> str | None:
    return None if config is None else _path(config, "config")


def _overrides(overrides: object) -> dict[str, object]:
    """Options that win over the config's, by their command-line names (as in a config)."""
    from shgen.commands.emit import EmitOptions

    if overrides is None:
        return {}
    if not isinstance(overrides, Mapping):
        raise ShgenError("overrides must be a mapping of option names to values")
    return EmitOptions.read_settings(overrides, "overrides")


def _settings(settings: Mapping[str, object], known: tuple[str, ...], where: str) -> dict[str, object]:
    unknown = sorted(set(settings) - set(known))
    if unknown:
        raise ShgenError(f"{where}: unknown setting {unknown[0]!r} (known: {', '.join(known)})")
    return dict(settings)


def __getattr__(name: str) -> object:
    """The result and option types, loaded with their commands."""
    if name in ("EmitOptions", "Outcome", "TradeoffOptions", "TradeoffResult"):
        from shgen.commands import emit, tradeoff, validate

        for module in (emit, tradeoff, validate):
            if hasattr(module, name):
                return getattr(module, name)
    raise AttributeError(f"module 'shgen.api' has no attribute {name!r}")
