"""Speed against accuracy on the user's own map: every variant's cost and its error against
ground truth integrated straight from the texels."""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from shgen import diagnostics
from shgen.coefficients import CoefficientSet
from shgen.cost import MOBILE_TARGETS, TARGETS, CostTarget, Figures, check_targets
from shgen.errors import ShgenError, VariantRefused
from shgen.expr import Construct, Function, Input, interpret
from shgen.fitting import DEFAULT_FIT_GRID
from shgen.forms import (
    ALL_FORMS,
    DEFAULT_FIT,
    FITTED_FORMS,
    FORM_ORDERS,
    FORM_RECORDS,
    FORM_TABLE,
    PRECISIONS,
    FitChoice,
    form_coefficients,
    prepare,
)
from shgen.forms.prepare import light_terms
from shgen.frames import Rotation, directions_in_frame, in_frame, lights_in_frame
from shgen.inputs import (
    ImageOptions,
    is_coefficient_file,
    load_coefficients,
    load_environment,
    remembered,
    turned,
)
from shgen.languages import LANGUAGES
from shgen.layouts import EnvironmentMap, Equirect
from shgen.lights import AUTO_MOST, each_count, find_lights
from shgen.model import EVALUATION_TYPES, EXPANDED_ORDER_LIMIT, light_values, make_function
from shgen.projection import evaluate, texel_irradiance
from shgen.sphere import ACCURACY_NORMALS, check_normals
from shgen.table import format_table as table_lines
from shgen.toolchain import gl, mobile

DEFAULT_ORDERS = tuple(range(1, 10))


@dataclass(frozen=True)
class Measured:
    order: int
    form: str
    precision: str
    costs: dict[str, Figures]  # each cost target's figures, by target name
    max_error: float  # max |error| / max |truth|
    rms_error: float  # rms error / rms truth
    mean_error: float  # mean signed error / mean truth
    gpu_ms_per_million_normals: float | None
    front: frozenset[str] = frozenset()  # the targets on whose Pareto front it is
    lights: int = 0  # compact lights modelled analytically beside the SH sum
    lobes: int | None = None  # of a form that takes --lobes
    fit_over: str | None = None  # where a fitted form is fitted (--fit-over)
    clamped: bool = False  # returns max(value, 0) (--clamp)
    function: Function | None = field(default=None, compare=False, repr=False)  # what was measured

    @property
    def label(self) -> str:
        """order 3, order 3 + 1 light, or 12 lobes fitted to order 9."""
        base = f"order {self.order}"
        if FORM_RECORDS[self.form].fitted:
            base = f"fitted to order {self.order}"
            if self.lobes is not None:
                base = f"{self.lobes} lobes {base}"
        base = " ".join([base, *self._choices()])
        if not self.lights:
            return base
        return f"{base} + {self.lights} light{'s' if self.lights > 1 else ''}"

    def _choices(self) -> list[str]:
        """How it was fitted and clamped, where not by default: over latlong, clamped."""
        over = [f"over {self.fit_over}"] if self.fit_over is not None and self.fit_over != DEFAULT_FIT_GRID else []
        return over + (["clamped"] if self.clamped else [])

    @property
    def form_spelled(self) -> str:
        """The form, with what was chosen for it other than the defaults: sg (8 lobes, over latlong)."""
        lobes = [f"{self.lobes} lobes"] if self.lobes is not None and self.lobes != DEFAULT_FIT.lobes else []
        chosen = lobes + self._choices()
        return f"{self.form} ({', '.join(chosen)})" if chosen else self.form

    def as_dict(self) -> dict[str, object]:
        return {
            "order": self.order,
            "lights": self.lights,
            "form": self.form,
            **({"lobes": self.lobes} if self.lobes is not None else {}),
            **({"fit_over": self.fit_over} if self.fit_over is not None else {}),
            **({"clamped": True} if self.clamped else {}),
            "precision": self.precision,
            "max_error": self.max_error,
            "rms_error": self.rms_error,
            "mean_error": self.mean_error,
            "gpu_ms_per_million_normals": self.gpu_ms_per_million_normals,
            **{
                name: {**{m: _json_number(v) for m, v in figures.items()}, "pareto": name in self.front}
                for name, figures in self.costs.items()
            },
        }

    def rank(self, target: CostTarget) -> tuple[float, ...]:
        return target.rank(self.costs[target.name])


def _json_number(value: float) -> int | float:
    return int(value) if float(value).is_integer() else value


@dataclass(frozen=True)
class GroundTruth:
    normals: np.ndarray
    values: np.ndarray  # (K, 3) of the quantity
    description: str


def time_per_normal(function: Function, repeats: int = 20) -> float:
    """GPU nanoseconds per normal (= milliseconds per million normals) over a 1024 x 1024 grid,
    timed with GL time queries, less the same pass with a function that returns its input."""
    glsl = LANGUAGES["glsl"]
    normals = np.random.default_rng(0).normal(size=(1024 * 1024, 3)).astype(np.float32)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    constants = np.asarray(function.uniforms) if function.uniforms else None
    timed = gl.median_draw_time(glsl.standalone_harness(function)("330"), normals, constants, repeats)
    baseline = Function((), Construct((Input(0), Input(1), Input(2))))
    empty = gl.median_draw_time(glsl.standalone_harness(baseline)("330"), normals, None, repeats)
    return max(timed - empty, 0.0) / len(normals)


def _check_quantity(quantity: str) -> None:
    if quantity == "sky":
        raise ShgenError("accuracy against the texels is measured for radiance and irradiance, not sky")


def ground_truth(paths: list[str], options: ImageOptions, quantity: str) -> GroundTruth:
    _check_quantity(quantity)
    if is_coefficient_file(paths[0]):
        normals = check_normals(ACCURACY_NORMALS)
        stored = load_coefficients(paths, None, options)
        values = evaluate(stored.values, normals, quantity) + light_values(
            light_terms(stored.lights, quantity), normals
        )
        return GroundTruth(
            normals, values, f"the coefficient file's own order-{stored.order} SH sum (no texels to integrate)"
        )
    environment, _ = load_environment(paths, options)
    return truth_from_texels(environment, quantity, options.rotate)


def truth_from_texels(environment: EnvironmentMap, quantity: str, rotation: Rotation | None = None) -> GroundTruth:
    """The texels' irradiance at the accuracy normals; of the map turned by `rotation`, which
    shows at n what the map shows at R^T n."""
    normals = check_normals(ACCURACY_NORMALS)
    looked_up = normals if rotation is None else rotation.seen_from(normals)
    irradiance = texel_irradiance(environment, looked_up)
    values = irradiance / math.pi if quantity == "radiance" else irradiance
    return GroundTruth(normals, values, f"brute-force integration over every texel at {len(normals)} normals")


def load_for_measuring(
    inputs: list[str], image: ImageOptions, quantity: str, highest_order: int
) -> tuple[list[CoefficientSet], GroundTruth]:
    """The coefficients to build variants from (a file's own order, or the image projected to
    `highest_order`), one set per number of lights taken out of the map (--lights N: 0 .. N,
    auto: 0 .. as many as are found, up to lights.AUTO_MOST), and the ground truth to measure
    them against."""
    if is_coefficient_file(inputs[0]):
        return [load_coefficients(inputs, None, image)], ground_truth(inputs, image, quantity)
    sets, truth = remembered(
        ("measuring", image, quantity, highest_order),
        inputs,
        lambda: _images_for_measuring(inputs, image, quantity, highest_order),
    )
    return list(sets), truth


def _images_for_measuring(
    inputs: list[str], image: ImageOptions, quantity: str, highest_order: int
) -> tuple[tuple[CoefficientSet, ...], GroundTruth]:
    if image.lights == 0:
        return (load_coefficients(inputs, highest_order, image),), ground_truth(inputs, image, quantity)
    _check_quantity(quantity)
    environment, _ = load_environment(inputs, image)
    truth = truth_from_texels(environment, quantity, image.rotate)
    return tuple(measuring_sets(inputs, image, highest_order, environment)), truth


def measuring_sets(
    inputs: list[str], image: ImageOptions, highest_order: int, environment: EnvironmentMap
) -> list[CoefficientSet]:
    """load_for_measuring's coefficient sets, for a map already in memory."""
    if image.lights == 0:
        return [load_coefficients(inputs, highest_order, image)]
    found = find_lights(environment, AUTO_MOST if image.lights == "auto" else int(image.lights))
    # What an engine's world depends on (profiles.texture_kind): the map as an equirect or a cube.
    details = {"texture": "equirect" if isinstance(environment, Equirect) else "cube"}
    sets = [
        CoefficientSet(highest_order, values, (), dict(details), kept.lights)
        for kept, values in each_count(found, highest_order)
    ]
    if image.rotate is not None:  # the lights and the rest turn with the map
        sets = [turned(coefficients, image.rotate) for coefficients in sets]
    return sets


def errors(result: np.ndarray, truth: np.ndarray) -> tuple[float, float, float]:
    error = result - truth
    peak = max(float(np.abs(truth).max()), np.finfo(float).tiny)
    rms = max(float(np.sqrt(np.mean(truth**2))), np.finfo(float).tiny)
    mean = float(np.mean(truth)) or np.finfo(float).tiny
    return (
        float(np.abs(error).max() / peak),
        float(np.sqrt(np.mean(error**2)) / rms),
        float(np.mean(error) / mean),
    )


# Seconds one variant takes to build, count and measure, on this project's 2-core machine: a
# recurrence at order 60 took 12.6 s, growing as the cube of the order; a bound, not a promise.
MEASURE_SECONDS_AT_60 = 12.6
MEASURE_BUDGET = 600.0  # seconds of measuring a command takes on before it refuses


def budget_problem(orders: Sequence[int], forms: Sequence[str], precisions: Sequence[str]) -> str | None:
    """Why a request would measure for many minutes (orders 1-101 in every form), saying how long
    it would take and what to ask for instead; None when it is within the bound."""
    expanded = [o for o in orders if o <= EXPANDED_ORDER_LIMIT]
    seconds = 0.0
    for form in forms:
        for order in expanded if FORM_RECORDS[form].expands else orders:
            seconds += len(precisions) * (0.05 + MEASURE_SECONDS_AT_60 * (order / 60.0) ** 3)
    if seconds <= MEASURE_BUDGET:
        return None
    return (
        f"measuring orders {min(orders)}-{max(orders)} in {len(forms)} form(s) would take about"
        f" {seconds / 60:.0f} minutes (the bound is {MEASURE_BUDGET / 60:.0f}); ask for fewer or lower --orders"
    )


def chosen_targets(asked: tuple[str, ...] | None) -> tuple[str, ...]:
    """The cost targets to count on: those asked for (refused before any work when their
    compilers are not built), or by default the mobile GPUs whose compilers are built (the three
    of them after setup), or SPIR-V alone where none is, said once on stderr."""
    if asked is not None:
        check_targets(asked)
        return asked
    usable = tuple(name for name in MOBILE_TARGETS if mobile.missing_reason((mobile.GPUS[name],)) is None)
    if len(usable) < len(MOBILE_TARGETS):
        why = mobile.missing_reason()
        diagnostics.warn(f"costs are SPIR-V counts only: {why}" if not usable else f"some GPUs left out: {why}")
    return usable or ("spirv",)


def measure(
    sets: Sequence[CoefficientSet],
    truth: GroundTruth,
    quantity: str,
    orders: tuple[int, ...] = DEFAULT_ORDERS,
    forms: tuple[str, ...] = ALL_FORMS,
    precisions: tuple[str, ...] = PRECISIONS,
    prune: float = 0.0,
    window: str = "none",
    targets: tuple[str, ...] = ("spirv",),
    fit: FitChoice = DEFAULT_FIT,
    clamp: bool = False,
) -> list[Measured]:
    """Every (order, form, precision) of every coefficient set (one per light count), with its
    figures on each target, sorted by the first target's cost, each target's Pareto front marked.
    Each function is built for normals of `fit.frame` (the world emit writes it for) and measured
    at the truth's normals written in that world."""
    built = list(_variants(sets, quantity, orders, forms, precisions, prune, window, fit, clamp))
    if not built:
        raise ShgenError(
            "no variant to measure: zh3 is built at order 3 and zh3-hallucinated at order 2, and with --prune"
            " neither they nor the fitted forms (" + ", ".join(FITTED_FORMS) + ") are built"
        )
    jobs = [(function, TARGETS[name]) for *_, function in built for name in targets]
    # Counting a cost runs compilers: processes, which run side by side.
    with ThreadPoolExecutor(max_workers=max(2, min(8, os.cpu_count() or 1))) as pool:
        figures = list(pool.map(lambda job: job[1].figures(job[0]), jobs))
    measured: list[Measured] = []
    normals = directions_in_frame(truth.normals, fit.frame)
    for index, (lights, order, form, precision, function) in enumerate(built):
        costs = dict(zip(targets, figures[index * len(targets) : (index + 1) * len(targets)], strict=True))
        timing = time_per_normal(function) if gl.has_hardware_gpu() else None
        result = interpret(function, normals, EVALUATION_TYPES[precision])
        errors_found = errors(result, truth.values)
        record = FORM_RECORDS[form]
        measured.append(
            Measured(
                order,
                form,
                precision,
                costs,
                *errors_found,
                timing,
                lights=lights,
                lobes=fit.lobes if record.lobed else None,
                fit_over=fit.grid if record.fitted else None,
                clamped=record.clamps(clamp),
                function=function,
            )
        )
    first = TARGETS[targets[0]]
    return mark_pareto(sorted(measured, key=lambda m: (*m.rank(first), m.max_error)), targets)


def _variants(
    sets: Sequence[CoefficientSet],
    quantity: str,
    orders: tuple[int, ...],
    forms: tuple[str, ...],
    precisions: tuple[str, ...],
    prune: float,
    window: str,
    fit: FitChoice,
    clamp: bool,
) -> Iterator[tuple[int, int, str, str, Function]]:
    """(lights, order, form, precision, function) of every variant asked for."""
    for coefficients in sets:
        lights = len(coefficients.lights)
        for order in orders:
            if order > coefficients.order:
                raise ShgenError(
                    f"order {order} asked for, but the coefficients only go up to order {coefficients.order}"
                )
            values = in_frame(coefficients.values[: order * order], fit.frame)
            in_world = lights_in_frame(coefficients.lights, fit.frame)
            plain = prepare(values, quantity, prune, window, in_world)
            for form in forms:
                if FORM_ORDERS.get(form, order) != order or (form in FORM_ORDERS and prune > 0.0):
                    continue  # ZH3 is one order (and keeps one term for band 2: nothing to prune)
                if FORM_RECORDS[form].fitted and (order != max(orders) or prune > 0.0):
                    continue  # fitted once, to the highest order measured; not a sum of terms to prune
                prepared = plain
                if form in FORM_ORDERS:
                    prepared = prepare(form_coefficients(values, form), quantity, prune, window, in_world)
                for precision in precisions:
                    clamped = FORM_RECORDS[form].clamps(clamp)
                    try:
                        function = make_function(prepared, form, precision, fit=fit, clamp=clamped).function
                    except VariantRefused as refused:  # another form or order may still hold it
                        diagnostics.warn(f"left out of the measurement: {refused}")
                        continue
                    yield lights, order, form, precision, function


def mark_pareto(measured: list[Measured], targets: tuple[str, ...]) -> list[Measured]:
    """On each target, a variant is on the front when no other costs at most as much and is
    strictly more accurate (or as accurate and strictly cheaper); cost is the target's first
    ranking figure."""
    marked = []
    for candidate in measured:
        front = set()
        for name in targets:
            metric = TARGETS[name].ranking[0]
            cost = candidate.costs[name][metric]
            dominated = any(
                (other.costs[name][metric] <= cost and other.max_error < candidate.max_error)
                or (other.costs[name][metric] < cost and other.max_error <= candidate.max_error)
                for other in measured
            )
            if not dominated:
                front.add(name)
        marked.append(replace(candidate, front=frozenset(front)))
    return marked


def cheapest_within(measured: list[Measured], max_error: float, target: str) -> Measured | None:
    """The variant within the error that costs least on the target (its ranking figures in
    order, then the smaller error, then fewer run-time constants)."""
    good = [m for m in measured if m.max_error <= max_error]

    def key(m: Measured) -> tuple[float, ...]:  # at a tie, fewer run-time constants to upload
        return (*m.rank(TARGETS[target]), m.max_error, len(m.function.uniforms) if m.function else 0)

    return min(good, key=key) if good else None


def format_table(measured: list[Measured], truth: GroundTruth) -> str:
    targets = [TARGETS[name] for name in measured[0].costs] if measured else []
    columns = [column for target in targets for column in target.columns]
    header = (
        "order",
        "lights",
        "form",
        "precision",
        *(column.header for column in columns),
        "max err",
        "rms err",
        "mean err",
        "GPU ms/Mnormal",
        "front",
    )
    rows = [header]
    for m in measured:
        spelled = [column.show(m.costs[target.name]) for target in targets for column in target.columns]
        rows.append(
            (
                str(m.order),
                str(m.lights),
                m.form_spelled,
                m.precision,
                *spelled,
                f"{m.max_error:.2e}",
                f"{m.rms_error:.2e}",
                f"{m.mean_error:+.2e}",
                "n/a" if m.gpu_ms_per_million_normals is None else f"{m.gpu_ms_per_million_normals:.3f}",
                ",".join(target.short for target in targets if target.name in m.front),
            )
        )
    lines = table_lines(rows, [k >= 4 or k == 1 for k in range(len(header))])
    gpu = "GPU time: n/a on the software renderer " + gl.renderer() if not gl.has_hardware_gpu() else ""
    notes = [
        f"errors against {truth.description}; front: the targets on whose Pareto front (cost against max error)"
        " the variant is",
        *(f"{target.short}: {target.rule}" for target in targets),
    ]
    return "\n".join([*lines, *notes, *([gpu] if gpu else [])]) + "\n"


def plot(measured: list[Measured], title: str) -> bytes:
    """Max error against cost, one panel per cost target, as PNG bytes (no time stamp: the same
    bytes every time, whatever the user's matplotlibrc says: drawn in matplotlib's own style)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.style

    with matplotlib.style.context("default"):
        return _drawn(measured, title)


def _drawn(measured: list[Measured], title: str) -> bytes:
    import io

    import matplotlib.pyplot as plt

    targets = [TARGETS[name] for name in measured[0].costs] if measured else [TARGETS["spirv"]]
    columns = min(2, len(targets))
    rows = math.ceil(len(targets) / columns)
    figure, panels = plt.subplots(rows, columns, figsize=(7 * columns, 4.5 * rows), dpi=110, squeeze=False)
    for index, axes in enumerate(panels.flat):
        if index < len(targets):
            _panel(axes, measured, targets[index], legend=index == 0)
        else:
            axes.set_visible(False)
    figure.suptitle(title)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", metadata={"Software": None, "Creation Time": None})
    plt.close(figure)
    return buffer.getvalue()


_COLOURS = {"high": "tab:blue", "medium": "tab:orange"}


def _panel(axes: Any, measured: list[Measured], target: CostTarget, legend: bool) -> None:
    """One target's panel: every variant at its cost and error, the target's front stepped."""
    metric = target.ranking[0]

    def cost(m: Measured) -> float:
        return m.costs[target.name][metric]

    for m in measured:
        axes.scatter(
            cost(m),
            m.max_error,
            marker=FORM_RECORDS[m.form].marker,
            color=_COLOURS[m.precision],
            edgecolors="black" if target.name in m.front else "none",
            linewidths=1.0,
            hatch="////" if m.lights else None,
            s=60 if m.lights else 40,
            zorder=3,
        )
        if len(measured) > 60 and target.name not in m.front:
            continue  # a crowded plot names the front only
        axes.annotate(
            str(m.order) + (f"+{m.lights}L" if m.lights else ""),
            (cost(m), m.max_error),
            fontsize=7,
            xytext=(3, 3),
            textcoords="offset points",
        )
    front = sorted((m for m in measured if target.name in m.front), key=lambda m: (cost(m), -m.max_error))
    axes.step(
        [cost(m) for m in front],
        [m.max_error for m in front],
        where="post",
        color="grey",
        linewidth=1,
        zorder=2,
        label="Pareto front",
    )
    axes.set_xscale("symlog", linthresh=1.0 if metric != "cycles" else 0.1)  # order 1 costs next to nothing
    axes.set_yscale("log")
    axes.set_xlabel(f"{target.title}: {target.unit}")
    axes.set_ylabel("max error / max value")
    axes.grid(True, which="both", linewidth=0.3)
    if not legend:
        return
    for form in FORM_TABLE:
        axes.scatter([], [], marker=form.marker, color="grey", label=form.name)
    for precision, colour in _COLOURS.items():
        axes.scatter([], [], marker="o", color=colour, label=f"{precision} precision")
    if any(m.lights for m in measured):
        axes.scatter([], [], marker="o", color="white", edgecolors="grey", hatch="////", s=60, label="+ lights (3+1L)")
    axes.legend(fontsize=7)
