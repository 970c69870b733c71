"""`shgen emit`: a snippet (and the packed form's constants) with a banner that records how
it was made, so that `validate` and a rerun reproduce it byte for byte."""

from __future__ import annotations

import argparse
import json
import math
import re
import shlex
from dataclasses import dataclass, replace
from pathlib import Path

from shgen import diagnostics
from shgen.atomic import Output
from shgen.basis import band_of
from shgen.coefficients import CoefficientSet
from shgen.cost import TARGETS, check_targets, parse_targets
from shgen.diagnostics import warn
from shgen.errors import ShgenError
from shgen.fitting import FITTED_ORDER
from shgen.forms import (
    ALL_FORMS,
    DEFAULT_FORM,
    FITTED_FORMS,
    FORM_RECORDS,
    LOBED_FORMS,
    PRECISIONS,
    UNEXPANDED_FORM,
    UNIFORM_FORMS,
)
from shgen.frames import FRAME_NAMES, FRAME_WORDS
from shgen.inputs import ImageOptions, is_coefficient_file, load_coefficients
from shgen.languages import LANGUAGE_NAMES, LANGUAGES, Language, reserved_by
from shgen.lights import LightSearch
from shgen.literals import float32_number, float_literal
from shgen.model import (
    HIGH_PRECISION_TOLERANCE,
    Built,
    Variant,
    build,
    build_cached,
    negativity_warning,
    variant_problem,
)
from shgen.options import (
    CLAMP_OPTION,
    DEFAULT_NAMES,
    FIT_OVER_OPTION,
    LOBES_OPTION,
    ORDER,
    PRUNE,
    QUANTITY,
    WINDOW,
    ArgumentParser,
    add_command_arguments,
    fraction,
)
from shgen.optionset import Option, OptionSet, Rule, nested, option
from shgen.profiles import PROFILE_NAMES, PROFILES
from shgen.sphere import ACCURACY_NORMALS, check_normals
from shgen.version import __version__

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
# GLSL ES 3.00 allows identifiers of 1024 characters; the include guard and the uniform array's
# name add to the function's, so names stay well inside that in every language.
NAME_MOST = 200


def target_list(text: str) -> tuple[str, ...]:
    """--gpu: cost targets, as a comma-separated list."""
    try:
        return parse_targets(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _function_name(text: str) -> str:
    if len(text) > NAME_MOST:
        raise argparse.ArgumentTypeError(f"a function name has at most {NAME_MOST} characters, got {len(text)}")
    # GLSL reserves every name with "__" in it and the gl_ prefix; WGSL forbids "_" alone.
    if not _IDENTIFIER.match(text) or text.startswith("gl_") or "__" in text or text == "_":
        raise argparse.ArgumentTypeError(f"{text[:60]!r} is not a usable shader function name")
    reserving = reserved_by(text)
    if reserving:
        raise argparse.ArgumentTypeError(f"{text!r} is a reserved or built-in name in {', '.join(reserving)}")
    return text


def _for_forms(options: EmitOptions, given: bool, forms: tuple[str, ...], refusal: str) -> str | None:
    """An option given (`given`) for a form it is not for is refused, unless --max-error
    chooses the form (and leaves the option out where the form it chooses takes none)."""
    return refusal if given and options.form not in forms and options.max_error is None else None


@dataclass(frozen=True)
class EmitOptions(OptionSet):
    """What a snippet depends on, in the order its banner records them."""

    lang: str | None = option(Option("--lang", "target language", choices=LANGUAGE_NAMES, required=True))
    order: int | None = option(ORDER)
    form: str = option(
        Option(
            "--form",
            "folded literals, folded with run-time constants (folded-uniform), packed run-time vec4 constants,"
            " recurrences, ZH3 (order 3; its estimate from order 2), or a form fitted to the SH sum's function:"
            " Valve's ambient cube, L1 with Geomerics' reconstruction, spherical Gaussians (--lobes)",
            ALL_FORMS,
            DEFAULT_FORM,
        )
    )
    precision: str = option(
        Option("--precision", "medium: mediump / min16float / half inside the function", PRECISIONS, "high")
    )
    lobes: int = option(LOBES_OPTION)
    fit_over: str = option(FIT_OVER_OPTION)
    clamp: bool = option(CLAMP_OPTION)
    quantity: str = option(QUANTITY)
    name: str | None = option(Option("--name", "name of the emitted function", parse=_function_name, metavar="NAME"))
    window: str = option(WINDOW)
    normalize: bool = option(
        Option(
            "--normalize",
            "normalize the normal inside the function (a zero or NaN normal then gives the band-0 value)",
            switch=True,
        )
    )
    prune: float = option(PRUNE)
    frame: str = option(
        Option(
            "--frame",
            "the world of the function's normals: gl (shgen's own), godot, unity, unreal or blender",
            FRAME_NAMES,
            "gl",
            quiet_default=True,
        )
    )
    profile: str | None = option(
        Option(
            "--profile",
            "the function takes normals in this engine's world, for the map as the engine is given it",
            PROFILE_NAMES,
        )
    )
    constants: str | None = option(
        Option("--constants", "where the packed form writes its values (default: OUTPUT.json)", metavar="FILE")
    )
    image: ImageOptions = nested(ImageOptions)
    gpu: tuple[str, ...] | None = option(
        Option(
            "--gpu",
            "count the function's cost on these targets (adreno-630, mali-g52, mali-g57, spirv) and record it in"
            " the banner; with --max-error the first decides what is cheapest (default spirv)",
            parse=target_list,
            metavar="LIST",
            quiet_default=True,
        )
    )
    # Resolved before anything is written: the banner records the variant it chose instead.
    max_error: float | None = option(
        Option(
            "--max-error",
            "emit the cheapest variant whose measured max error is at most E (overrides --order, --form and"
            " --precision)",
            parse=fraction,
            metavar="E",
            recorded=False,
        )
    )

    RULES = (
        Rule(
            ("--lobes", "--form"),
            lambda o: _for_forms(
                o, o.lobes != LOBES_OPTION.default, LOBED_FORMS, f"--lobes is for --form {' or '.join(LOBED_FORMS)}"
            ),
        ),
        Rule(
            ("--fit-over", "--form"),
            lambda o: _for_forms(
                o,
                o.fit_over != FIT_OVER_OPTION.default,
                FITTED_FORMS,
                f"--fit-over is for the fitted forms: {', '.join(FITTED_FORMS)}",
            ),
        ),
        Rule(
            ("--constants", "--form", "--max-error"),
            lambda o: _for_forms(
                o,
                bool(o.constants),
                UNIFORM_FORMS,
                f"--constants is for the forms with run-time constants: {', '.join(UNIFORM_FORMS)}",
            ),
        ),
        Rule(
            ("--lang", "--profile"),
            lambda o: (
                None
                if o.profile is None or o.language_profile in (None, o.profile)
                else f"--lang {o.lang} takes normals in the world of --profile {o.language_profile}:"
                f" --profile {o.profile} cannot apply"
            ),
        ),
        Rule(
            ("--frame", "--profile", "--lang"),
            lambda o: (
                None
                if o.frame == "gl" or o.world_profile is None
                else f"{o.world_setting} sets the world of the normals itself: give --frame or {o.world_setting},"
                " not both"
            ),
        ),
        # --max-error chooses the order, form and precision itself; an order not given is the
        # coefficient file's, checked when the function is built (a fitted form's is FITTED_ORDER
        # for an image, and what it refuses does not depend on the order).
        Rule(
            ("--order", "--form", "--prune"),
            lambda o: (
                None
                if o.max_error is not None or (o.order is None and not FORM_RECORDS[o.form].fitted)
                else variant_problem(o.order or FITTED_ORDER, o.variant)
            ),
        ),
    )

    @property
    def language_profile(self) -> str | None:
        """The engine profile whose world the language's functions take normals in, if any."""
        return LANGUAGES[str(self.lang)].profile if self.lang is not None else None

    @property
    def world_profile(self) -> str | None:
        """The engine profile whose world the normals are in: the one named, or the language's."""
        return self.profile or self.language_profile

    @property
    def world_setting(self) -> str:
        """The option that sets the world of the normals, where one does."""
        return f"--lang {self.lang}" if self.profile is None else "--profile"

    def variant_for(self, coefficients: CoefficientSet) -> Variant:
        """The variant, its frame the engine profile's for these coefficients where one is named
        (or where the language is one engine's)."""
        if self.world_profile is None:
            return self.variant
        return replace(self.variant, frame=PROFILES[self.world_profile].frame(coefficients))

    @property
    def variant(self) -> Variant:
        return Variant(
            self.quantity,
            self.form,
            self.precision,
            self.prune,
            self.window,
            self.normalize,
            self.frame,
            self.lobes,
            self.fit_over,
            self.clamp,
        )

    def resolved(self, order: int, output: str) -> EmitOptions:
        """With the order, the function name and the constants path filled in, as recorded."""
        constants = (self.constants or f"{output}.json") if self.form in UNIFORM_FORMS else None
        return self.with_values(order=order, name=self.name or DEFAULT_NAMES[self.quantity], constants=constants)


def parse_emit_words(words: list[str]) -> tuple[list[str], str, EmitOptions]:
    """(inputs, output, options) from the words after `shgen emit` (a banner's, which anyone may
    have written: no --help that would print and exit, no abbreviations)."""
    parser = ArgumentParser(prog="shgen emit", add_help=False, allow_abbrev=False)
    add_command_arguments(parser, EmitOptions, output=True)
    arguments = parser.parse_args(words)
    return list(arguments.inputs), str(arguments.output), EmitOptions.from_values(vars(arguments))


BANNER_HEAD = f"Code generated by shgen {__version__}. DO NOT EDIT."
REGENERATE_PREFIX = "Regenerate: "

_RETURNS = {
    "radiance": "radiance E(n)/pi leaving a white Lambertian surface (multiply by albedo)",
    "irradiance": "irradiance E(n) = integral L(w) max(0, n.w) dw",
    "sky": "the radiance field sum L_lm Y_lm(n) itself (for sky and background use)",
}


@dataclass(frozen=True)
class EmitRequest:
    """Everything an emitted snippet depends on."""

    inputs: tuple[str, ...]
    output: str
    options: EmitOptions  # with the order, name and constants path resolved
    chosen_by: str = ""  # why this variant, when --max-error chose it

    @property
    def language(self) -> Language:
        return LANGUAGES[str(self.options.lang)]

    @property
    def name(self) -> str:
        return str(self.options.name)

    def regenerate_command(self) -> str:
        return shlex.join(["shgen", "emit", *self.inputs, *self.options.words(), "-o", self.output])


def _coefficient_names(indices: tuple[int, ...]) -> str:
    names = []
    for index in indices:
        l = band_of(index)
        names.append(f"{l},{index - l * (l + 1)}")
    return " ".join(names)


def banner_lines(request: EmitRequest, coefficients: CoefficientSet, built: Built) -> list[str]:
    options = request.options
    prepared, shaped = built.prepared, built.shaped
    lines = [BANNER_HEAD, ""]
    lines += [
        f"Source: {given} sha256:{source.sha256}"
        for given, source in zip(request.inputs, coefficients.sources, strict=True)
    ]
    lines.append("Options: " + " ".join(options.words()))
    lines.append(REGENERATE_PREFIX + request.regenerate_command())
    if request.chosen_by:
        lines.append(f"Chosen by: {request.chosen_by}")
    lines.append("")
    lines.append(f"Returns {_RETURNS[options.quantity]}, linear RGB,")
    normal = LANGUAGES[str(options.lang)].printer.parameter
    lines.append(f"for a unit world-space normal {normal} ({FRAME_WORDS[built.variant.frame]}).")
    form = FORM_RECORDS[str(options.form)]
    source = f"fitted to the SH order-{prepared.order} sum's function" if form.fitted else f"SH order {prepared.order}"
    lines.append(f"Form: {form.description}, {source}, {options.precision} precision.")
    if form.summary is not None:
        lines.append(f"Fit: {form.summary(prepared.values, built.variant.fit)}.")
    lines += [f"The arrangement {note}." for note in shaped.function.notes]
    if options.clamp:
        lines.append("The result is clamped at 0 in every channel (--clamp): one max at full precision.")
    if options.normalize:
        lines.append("The normal is normalized on entry; a zero or NaN normal returns the band-0 value.")
    else:
        lines.append(f"{normal} must have unit length (nothing normalizes it; --normalize would).")
    if any(shaped.offset):
        lines.append("The band-0 term (the average) is added at full precision after the medium body.")
    if shaped.scale != 1.0:
        lines.append(
            f"The body evaluates 2^{round(math.log2(shaped.scale))} times less, to stay inside the"
            " medium-precision range; the result is scaled back at full precision (exact in binary)."
        )
    if prepared.window is not None and prepared.window.name != "none":
        lines.append(
            f"Window: {prepared.window.describe()} ({options.window}); the peak drops by {prepared.peak_loss:.3%}."
        )
    elif options.window == "auto":
        lines.append("Window: none needed (auto): the exact projection is already non-negative.")
    warning = negativity_warning(prepared, options.quantity, str(options.form))
    if warning:
        lines.append(f"Warning: {warning}.")
    lines += light_lines(coefficients, options.quantity)
    if prepared.colour is not None:
        colour = ", ".join(float_literal(c) for c in prepared.colour)
        kind = "function" if form.fitted else "polynomial"
        lines.append(f"The map's chroma is uniform: one scalar {kind} times the colour ({colour}).")
    if prepared.dropped:
        lines.append(
            f"Pruned {len(prepared.dropped)} of {prepared.order**2} coefficients (l,m: "
            f"{_coefficient_names(prepared.dropped)}) below {options.prune} of the maximum; that changes the"
            f" function by at most {prepared.pruning_error:.2e} of its maximum."
        )
    evaluation = "float16" if options.precision == "medium" else "float32"
    lights = " plus the lights" if prepared.lights else ""
    if built.fit_error is not None:
        lines.append(
            f"The fit is off the float64 SH sum of order {prepared.order}{lights} by at most"
            f" {built.fit_error:.2e} of its maximum ({len(check_normals())} normals)."
        )
        against = f"the float64 fit (its published formula, the fitted numbers){lights}"
    else:
        against = f"the float64 SH sum of order {prepared.order}{' as pruned' if prepared.dropped else ''}{lights}"
    if options.clamp:
        against += ", clamped at 0"
    lines.append(
        f"Measured: max |error| {built.max_error:.2e} of the maximum against {against}"
        f" ({evaluation} evaluation, {len(check_normals())} normals)."
    )
    lines += cost_lines(options.gpu or (), built)
    return lines


def cost_lines(targets: tuple[str, ...], built: Built) -> list[str]:
    """The banner's account of what the function costs on each target --gpu names, counted on
    its GLSL ES form called from a fragment shader (see docs/tradeoff.md)."""
    if not targets:
        return []
    spelled = []
    for name in targets:
        target = TARGETS[name]
        spelled.append(f"{target.title} {target.spelled(target.figures(built.function))}")
    return [f"Cost (GLSL ES, one fragment): {'; '.join(spelled)}."]


def light_lines(coefficients: CoefficientSet, quantity: str) -> list[str]:
    """The banner's account of the compact lights: each one, and what taking them changed."""
    search = coefficients.details.get("light_search")
    search = search if isinstance(search, LightSearch) else None
    if not coefficients.lights:
        # --lights auto that takes none writes what --lights 0 writes, byte for byte.
        asked = search.requested if search is not None else 0
        return [f"Lights: none found (--lights {asked})."] if asked not in (0, "auto") else []
    lines = []
    if search is not None and search.requested == "auto":
        lines.append(
            f"Lights chosen by --lights auto: of the {search.found} found, the first {len(coefficients.lights)}"
            " give the least error against the texels."
        )
    where = "added as c max(0, n.d) after the SH sum" + (", divided by pi" if quantity == "radiance" else "")
    if quantity == "sky":
        where = "not part of the returned sky field (light surfaces with them separately)"
    lines.append(
        f"Lights: {len(coefficients.lights)} compact light(s) taken out of the map before projection, {where}:"
    )
    for number, light in enumerate(coefficients.lights, start=1):
        direction = ", ".join(f"{v:.4f}" for v in light.direction)
        colour = ", ".join(f"{v:.4g}" for v in light.irradiance)
        lines.append(
            f"  {number}: d = ({direction}), irradiance at normal incidence ({colour}),"
            f" angular radius {math.degrees(light.angular_radius):.2f} deg."
        )
    errors = search.errors if search is not None else ()
    if len(errors) > len(coefficients.lights):
        lines.append(
            f"Against the texels' irradiance, order {coefficients.order}: max error {errors[0]:.2e} without lights,"
            f" {errors[len(coefficients.lights)]:.2e} with them (float64, {ACCURACY_NORMALS} normals)."
        )
    return lines


def snippet_text(request: EmitRequest, coefficients: CoefficientSet, built: Built) -> str:
    return request.language.snippet(banner_lines(request, coefficients, built), request.name, built.function)


def constants_text(request: EmitRequest, built: Built) -> str:
    """The packed form's run-time values, for the engine to upload (std140: one vec4 each), as
    the float32 values the shader gets."""
    function = built.function
    document = {
        "shgen": __version__,
        "function": request.name,
        "uniform": request.language.printer(request.name).uniform_name(),
        "colour": [float32_number(c) for c in built.prepared.colour] if built.prepared.colour else None,
        "vectors": [
            {"multiplies": label, "value": [float32_number(v) for v in row]}
            for label, row in zip(function.uniform_labels, function.uniforms, strict=True)
        ],
    }
    return json.dumps(document, indent=2) + "\n"


def choose_variant(inputs: list[str], options: EmitOptions) -> tuple[EmitOptions, str]:
    """--max-error: measure every variant on the map, keep the cheapest that is good enough.
    Returns the options with that order, form and precision, and the banner's account of it."""
    from shgen import measure  # only --max-error measures: a plain emit need not import it

    assert options.max_error is not None
    targets = options.gpu or ("spirv",)
    sets, truth = measure.load_for_measuring(inputs, options.image, options.quantity, max(measure.DEFAULT_ORDERS))
    orders = tuple(order for order in measure.DEFAULT_ORDERS if order <= sets[0].order)
    measured = measure.measure(
        sets,
        truth,
        options.quantity,
        orders,
        prune=options.prune,
        window=options.window,
        targets=targets[:1],
        fit=options.variant_for(sets[0]).fit,  # in the world the snippet will be written for
        clamp=options.clamp,
    )
    deciding = TARGETS[targets[0]]
    best = measure.cheapest_within(measured, options.max_error, deciding.name)
    if best is None:
        closest = min(measured, key=lambda m: m.max_error)
        raise ShgenError(
            f"no variant reaches --max-error {options.max_error:g}: the best measured is"
            f" {closest.max_error:.3g} ({closest.label}, {closest.form}, {closest.precision} precision)"
        )
    qualifying = sum(m.max_error <= options.max_error for m in measured)
    account = (
        f"--max-error {options.max_error:g}: {best.label}, {best.form}, {best.precision} precision,"
        f" {deciding.spelled(best.costs[deciding.name])} on {deciding.title}, measured max error"
        f" {best.max_error:.3g} against"
        f" {truth.description}; the cheapest of {qualifying} of {len(measured)} variants within it"
    )
    diagnostics.note(f"chose {account}")
    record = FORM_RECORDS[best.form]
    lobes = options.lobes if record.lobed else LOBES_OPTION.default  # --lobes is sg's alone
    fit_over = options.fit_over if record.fitted else FIT_OVER_OPTION.default
    clamp = record.clamps(options.clamp)
    chosen = options.with_values(
        order=best.order,
        form=best.form,
        precision=best.precision,
        lobes=lobes,
        fit_over=fit_over,
        clamp=clamp,
        max_error=None,
    )
    if not is_coefficient_file(inputs[0]):  # the light count measured, which a rerun takes the same way
        chosen = chosen.with_values(image=chosen.image.with_values(lights=best.lights))
    return chosen, account


def check_accuracy(coefficients: CoefficientSet, built: Built) -> None:
    """Refuse a snippet that would fail `validate`: its float32 evaluation must match the SH sum
    it stands for within the tolerance. Name a variant that passes, where one does."""
    if built.float32_error <= HIGH_PRECISION_TOLERANCE:
        return
    variant, order = built.variant, built.prepared.order
    advice = f"no form reaches it at order {order}; a lower --order may"
    if FORM_RECORDS[variant.form].expands:
        other = build(coefficients.values, replace(variant, form=UNEXPANDED_FORM), coefficients.lights)
        if other.float32_error <= HIGH_PRECISION_TOLERANCE:
            advice = f"--form {UNEXPANDED_FORM} at order {order} measures {other.float32_error:.2e}"
    raise ShgenError(
        f"the {variant.form} form at order {order} loses digits to cancellation in float32: measured max error"
        f" {built.float32_error:.2e} of the maximum, above the {HIGH_PRECISION_TOLERANCE:g} that validate"
        f" requires; {advice}"
    )


def planned_outputs(output: str, options: EmitOptions) -> list[Output]:
    """The snippet and, for the packed form (or a --max-error that may choose it), its constants."""
    language = LANGUAGES[str(options.lang)]
    planned = [Output(Path(output), "-o", language.extensions)]
    if options.form in UNIFORM_FORMS or options.max_error is not None:
        planned.append(Output(Path(options.constants or f"{output}.json"), "--constants", (".json",)))
    return planned


@dataclass(frozen=True)
class Emitted:
    """What `emit` writes, in memory: the snippet and, for the packed form, its constants."""

    request: EmitRequest
    snippet: str
    constants: str | None

    def files(self, snippet_path: Path | None = None, constants_path: Path | None = None) -> list[tuple[Path, str]]:
        """(path, text) of each file: where the request names them, unless told otherwise."""
        files = [(snippet_path or Path(self.request.output), self.snippet)]
        if self.constants is not None:
            files.append((constants_path or Path(str(self.request.options.constants)), self.constants))
        return files


def emit_files(
    inputs: list[str],
    output: str,
    options: EmitOptions,
    coefficients: CoefficientSet | None = None,
    read_from: list[str] | None = None,
) -> Emitted:
    """What `emit` writes, in memory. `inputs` and `output` are as the banner records them;
    `read_from` are the inputs' paths from here where they differ (a config file's folder), and
    `coefficients`, when given, are theirs, loaded at least to the order asked for."""
    refuse_before_work(options)
    sources = read_from or inputs
    chosen_by = ""
    if options.max_error is not None:
        options, chosen_by = choose_variant(sources, options)
        options.consistent()
    if options.order is None and FORM_RECORDS[options.form].fitted and not is_coefficient_file(sources[0]):
        options = options.with_values(order=FITTED_ORDER)  # a fitted form's fit to as much of the map as counts
    coefficients = coefficients_at_order(sources, options, coefficients)
    options = settled_light_count(options, coefficients)
    request = EmitRequest(tuple(inputs), output, options.resolved(coefficients.order, output), chosen_by)
    built = build_checked(request.options, coefficients)
    constants = constants_text(request, built) if request.options.form in UNIFORM_FORMS else None
    return Emitted(request, snippet_text(request, coefficients, built), constants)


def refuse_before_work(options: EmitOptions) -> None:
    """The options' rules, and the compilers --gpu names: all checked before any projection."""
    options.consistent()
    if options.gpu:
        check_targets(options.gpu)


def coefficients_at_order(sources: list[str], options: EmitOptions, given: CoefficientSet | None) -> CoefficientSet:
    """The coefficients at the order asked for: `given` truncated, or projected again where
    they hold too few bands or lights chosen for another order."""
    # An automatic light count is chosen for the order: another order's set may hold others.
    rechoose = options.image.lights == "auto" and given is not None and options.order != given.order
    if given is None or rechoose or (options.order is not None and options.order > given.order):
        # Projected again at the chosen order, as the regenerate command will: the same bytes.
        return load_coefficients(sources, options.order, options.image)
    if options.order is not None and options.order < given.order:
        return given.truncated(options.order)
    return given


def settled_light_count(options: EmitOptions, coefficients: CoefficientSet) -> EmitOptions:
    """--lights auto that took no light is recorded as --lights 0, so both write the same bytes."""
    if options.image.lights == "auto" and not coefficients.lights:
        return options.with_values(image=options.image.with_values(lights=0))
    return options


def build_checked(options: EmitOptions, coefficients: CoefficientSet) -> Built:
    """The function, once its negativity is reported and its float32 accuracy holds."""
    built = build_cached(coefficients.values, options.variant_for(coefficients), coefficients.lights)
    warning = negativity_warning(built.prepared, options.quantity, built.variant.form)
    if warning:
        warn(warning)
    check_accuracy(coefficients, built)
    return built
