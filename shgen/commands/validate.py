"""`shgen validate`: recover each snippet's input and options from its banner, compile and run
it, and compare the result with the numpy float64 evaluation of the same coefficients."""

from __future__ import annotations

import json
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shgen.atomic import is_safe_text
from shgen.commands.emit import REGENERATE_PREFIX, EmitOptions, parse_emit_words
from shgen.diagnostics import silenced
from shgen.errors import ShgenError
from shgen.expr import interpret
from shgen.images import file_sha256
from shgen.inputs import load_coefficients
from shgen.languages import BANNER_LINE_MOST, LANGUAGES, Language
from shgen.model import HIGH_PRECISION_TOLERANCE, build, clamped, variant_values
from shgen.reading import read_text
from shgen.sphere import check_normals
from shgen.table import format_table as table_lines
from shgen.toolchain.tools import ToolFailure

# Of the largest |value| over the sphere. A backend that really evaluates in half (the Metal
# stand-in with a half body) is compared with the float16 emulation of the same expression,
# within two half-precision steps at the maximum, since its compiler may keep a product in
# float before it rounds; every other run is compared with the float64 SH sum.
HALF_TOLERANCE = 2.0**-9


@dataclass(frozen=True)
class SnippetRecipe:
    """What a snippet's banner says it was made from."""

    options: EmitOptions
    inputs: tuple[Path, ...]
    constants: Path | None

    @property
    def language(self) -> Language:
        return LANGUAGES[str(self.options.lang)]


@dataclass(frozen=True)
class Outcome:
    path: Path
    recipe: SnippetRecipe
    backend: str
    max_deviation: float | None
    rms_deviation: float | None
    problem: str | None

    compared_with: str = "float64"

    @property
    def tolerance(self) -> float:
        return HALF_TOLERANCE if self.compared_with == "float16" else HIGH_PRECISION_TOLERANCE

    @property
    def ok(self) -> bool:
        return self.problem is None and self.max_deviation is not None and self.max_deviation <= self.tolerance


_SOURCE_LINE = re.compile(r"// Source: .+ sha256:([0-9a-f]{64})\Z")


def _banner_sources(path: Path, text: str) -> list[str]:
    """The sha256 of each input the banner names, from its Source lines."""
    digests = []
    for line in text.splitlines():
        if line.startswith("// Source: "):
            found = _SOURCE_LINE.match(line)
            if found is None:
                raise ShgenError(f"{path}: a banner Source line is not 'PATH sha256:DIGEST' as shgen writes it")
            digests.append(found.group(1))
    return digests


def read_recipe(path: Path, text: str) -> SnippetRecipe:
    line = next((line for line in text.splitlines() if line.startswith("// " + REGENERATE_PREFIX)), None)
    if line is None:
        raise ShgenError(f"{path}: not a shgen snippet (no '// {REGENERATE_PREFIX}...' line in its banner)")
    if len(line) > BANNER_LINE_MOST:
        raise ShgenError(f"{path}: the banner's regenerate line is longer than shgen writes ({len(line)} characters)")
    try:
        words = shlex.split(line[len("// " + REGENERATE_PREFIX) :])
    except ValueError as error:
        raise ShgenError(f"{path}: the banner's regenerate line cannot be read: {error}") from None
    if words[:2] != ["shgen", "emit"]:
        raise ShgenError(f"{path}: the banner's regenerate line is not a 'shgen emit' command")
    given_inputs, _, options = parse_emit_words(words[2:])
    hashes = _banner_sources(path, text)
    if len(hashes) != len(given_inputs):
        raise ShgenError(f"{path}: the banner names {len(given_inputs)} inputs but {len(hashes)} hashes")
    inputs = tuple(_locate_input(path, given, digest) for given, digest in zip(given_inputs, hashes, strict=True))
    constants = None
    if options.constants:
        constants = next((c for c in _candidates(path, options.constants) if c.is_file()), None)
        if constants is None:
            raise ShgenError(f"{path}: its constants file {options.constants} was not found")
    return SnippetRecipe(options, inputs, constants)


def _candidates(snippet: Path, given: str) -> list[Path]:
    """Where a recorded path may be: from the working folder, or from the snippet's folder or
    any folder above it (a config file's folder, which its regenerate command runs from)."""
    if Path(given).is_absolute():
        return [Path(given)]
    return [Path(given), *(folder / given for folder in (snippet.parent, *snippet.parent.resolve().parents))]


def _locate_input(snippet: Path, given: str, digest: str) -> Path:
    """The recorded input whose sha256 matches."""
    existing = [c for c in _candidates(snippet, given) if c.is_file()]
    for candidate in existing:
        if file_sha256(candidate) == digest:
            return candidate
    if existing:
        raise ShgenError(f"{snippet}: its input {given} has changed since the snippet was made (sha256 differs)")
    raise ShgenError(f"{snippet}: its input {given} was not found (looked in . and from {snippet.parent} up)")


def read_constants(path: Path | None, vectors: int) -> np.ndarray | None:
    """The packed values as an engine would upload them: from the constants file, which must
    hold the `vectors` vec4s the snippet's uniform array declares, each finite in float32."""
    if path is None:
        return None
    try:
        document = json.loads(read_text(path, what="constants file"))
        values = np.array([vector["value"] for vector in document["vectors"]], dtype=np.float64)
    except (ValueError, KeyError, TypeError, RecursionError) as error:
        raise ShgenError(f"{path}: not a shgen constants file: {str(error)[:100]}") from None
    if values.shape != (vectors, 4) or not np.all(np.abs(values) <= np.finfo(np.float32).max):
        raise ShgenError(f"{path}: the snippet's uniform array is {vectors} vec4s of finite float32 numbers")
    return values


# A float literal as the printers write them (a point or an exponent, maybe a suffix); not inside
# a name (vec3, float16_t). Integers are not literals a user may tune: array sizes and indices.
_FLOAT_LITERAL = re.compile(
    r"(?<![\w.])(?:[0-9]+\.[0-9]*|\.[0-9]+|[0-9]+(?=[eE]))(?:[eE][+-]?[0-9]+)?[fFhH]?(?![\w.])", re.ASCII
)


def _skeleton(line: str) -> str:
    """The line with each float literal replaced by a NUL, which no code line may hold itself."""
    return _FLOAT_LITERAL.sub("\0", line)


def _code_lines(text: str) -> list[tuple[int, str]]:
    """(line number, line) of every line that is neither blank nor a whole-line comment."""
    lines = enumerate(text.split("\n"), 1)
    return [(number, line) for number, line in lines if line.strip() and not line.lstrip().startswith("//")]


def foreign_text(snippet: str, expected: str) -> str | None:
    """Why a snippet is not what shgen writes for its banner's recipe, or None. Its code lines
    (neither blank nor whole-line comments) must be the ones shgen prints for that recipe, where
    only float literals may differ (so an edited constant is measured, not refused); its comment
    lines must be plain text that cannot reach the next line. Checked before anything compiles
    it: text that is no part of the function (a declaration, a directive, a call) never reaches
    a compiler or a CPU."""
    for number, line in enumerate(snippet.split("\n"), 1):
        if line.lstrip().startswith("//") and (not is_safe_text(line) or line.endswith("\\")):
            return f"line {number}: a comment holds a character no banner has; not compiled"
        if len(line) > BANNER_LINE_MOST:
            return f"line {number}: longer than any line shgen writes; not compiled"
    found, wanted = _code_lines(snippet), _code_lines(expected)
    for (number, line), (_, reference) in zip(found, wanted, strict=False):
        if not (line.isascii() and line.isprintable()) or _skeleton(line) != _skeleton(reference):
            return (
                f"line {number}: not what shgen writes for this banner's options"
                " (only constants may be edited); not compiled"
            )
    if len(found) != len(wanted):
        where = found[len(wanted)][0] if len(found) > len(wanted) else len(snippet.split("\n"))
        return f"line {where}: the code does not end where shgen's does; not compiled"
    return None


def check_snippet(path: Path, in_browser: bool = False) -> Outcome:
    """`in_browser`: GLSL ES runs in WebGL2 in headless Chromium instead of desktop GL."""
    text = read_text(path, what="snippet")
    recipe = read_recipe(path, text)
    options, language = recipe.options, recipe.language
    coefficients = load_coefficients([str(p) for p in recipe.inputs], options.order, options.image)
    normals = check_normals()
    built = build(coefficients.values, options.variant_for(coefficients), coefficients.lights)
    reference = clamped(variant_values(built.prepared, built.variant, normals, built.target), built.variant.clamp)
    scale = max(float(np.abs(reference).max()), np.finfo(np.float64).tiny)
    compared_with = "float64"
    if options.precision == "medium" and language.medium_in_half():
        reference = interpret(built.function, normals, np.float16)
        compared_with = "float16"
    backend = language.backend_for(in_browser)
    problem = foreign_text(text, language.snippet([], str(options.name), built.function))
    if problem is not None:  # nothing is compiled, let alone run
        return Outcome(path, recipe, backend, None, None, problem)
    try:
        constants = read_constants(recipe.constants, len(built.function.uniforms))
        result = language.run(text, str(options.name), normals, constants, in_browser)
    except ToolFailure as failure:
        return Outcome(path, recipe, backend, None, None, " ".join(str(failure).split())[:300])
    deviation = np.abs(result - reference) / scale
    if not np.all(np.isfinite(result)):
        return Outcome(path, recipe, backend, None, None, "the snippet returned NaN or infinity")
    rms = float(np.sqrt(np.mean(deviation**2)))
    return Outcome(path, recipe, backend, float(deviation.max()), rms, None, compared_with)


def _row(outcome: Outcome) -> tuple[str, ...]:
    options = outcome.recipe.options
    described = (str(options.lang), str(options.order), options.form, options.precision, options.quantity)
    verdict = "ok" if outcome.ok else f"FAIL: {outcome.problem or f'deviation above {outcome.tolerance:g}'}"
    return (
        str(outcome.path),
        *described,
        outcome.backend,
        outcome.compared_with,
        f"{outcome.max_deviation:.2e}" if outcome.max_deviation is not None else "-",
        f"{outcome.rms_deviation:.2e}" if outcome.rms_deviation is not None else "-",
        verdict,
    )


def format_table(outcomes: list[Outcome]) -> str:
    header = (
        "snippet",
        "lang",
        "order",
        "form",
        "precision",
        "quantity",
        "ran on",
        "vs",
        "max dev",
        "rms dev",
        "result",
    )
    lines = table_lines([header, *(_row(outcome) for outcome in outcomes)])
    note = (
        f"deviations are |snippet - reference| / max |reference| over {len(check_normals())} normals;"
        " the reference is the float64 SH sum, or a fitted form's float64 fit (either clamped at 0 where --clamp is)"
        f" (tolerance {HIGH_PRECISION_TOLERANCE:g}), or the float16 emulation of the emitted expression where"
        f" the backend evaluates in half (tolerance {HALF_TOLERANCE:g})"
    )
    notes = [note, BROWSER_NOTE] if _ran_in_browser(outcomes) else [note]
    return "\n".join([*lines, *notes]) + "\n"


def _ran_in_browser(outcomes: list[Outcome]) -> bool:
    return any("SwiftShader" in outcome.backend for outcome in outcomes)


BROWSER_NOTE = (
    "GLSL ES ran in WebGL2 in headless Chromium; SwiftShader computes mediump at float32, so what"
    " medium precision loses is measured by the float16 emulation (the snippet's banner), not by this run"
)


def as_dict(outcome: Outcome) -> dict[str, object]:
    options = outcome.recipe.options
    return {
        "path": str(outcome.path),
        "lang": options.lang,
        "order": options.order,
        "form": options.form,
        "precision": options.precision,
        "quantity": options.quantity,
        "ran_on": outcome.backend,
        "compared_with": outcome.compared_with,
        "max_deviation": outcome.max_deviation,
        "rms_deviation": outcome.rms_deviation,
        "tolerance": outcome.tolerance,
        "ok": outcome.ok,
        "problem": outcome.problem,
    }


def validate_paths(files: list[str], in_browser: bool = False) -> list[Outcome]:
    with silenced():
        return [check_snippet(Path(file), in_browser) for file in files]


def report(outcomes: list[Outcome], output_format: str = "text") -> str:
    if output_format == "json":
        document: dict[str, object] = {"snippets": [as_dict(o) for o in outcomes], "ok": all(o.ok for o in outcomes)}
        if _ran_in_browser(outcomes):
            document["note"] = BROWSER_NOTE
        return json.dumps(document, indent=2) + "\n"
    return format_table(outcomes)
