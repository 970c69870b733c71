"""`shgen tradeoff`: every variant's cost and accuracy on the user's map, as a table, JSON and
a plot."""

from __future__ import annotations

import argparse
import functools
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

from shgen import measure
from shgen.basis import MAX_ORDER
from shgen.commands.emit import target_list
from shgen.cost import TARGETS
from shgen.forms import ALL_FORMS, FITTED_FORMS, FORM_RECORDS, LOBED_FORMS, PRECISIONS, FitChoice
from shgen.inputs import ImageOptions
from shgen.options import CLAMP_OPTION, FIT_OVER_OPTION, LOBES_OPTION, PRUNE, QUANTITY, WINDOW
from shgen.optionset import Option, OptionSet, Rule, nested, option


def _order_list(text: str) -> tuple[int, ...]:
    """'1-9', '3,5,7' or '1-3,9'."""
    orders: list[int] = []
    try:
        for part in text.split(","):
            low, _, high = part.partition("-")
            first, last = int(low), int(high or low)
            if not 1 <= first <= last <= MAX_ORDER:
                raise argparse.ArgumentTypeError(f"orders are from 1 to {MAX_ORDER}, low to high; got {text[:40]!r}")
            orders += range(first, last + 1)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected orders like 1-9 or 3,5,7, got {text[:40]!r}") from None
    if not orders:
        raise argparse.ArgumentTypeError(f"orders must be at least 1, got {text[:40]!r}")
    return tuple(sorted(set(orders)))


def choice_list(text: str, choices: tuple[str, ...]) -> tuple[str, ...]:
    """The distinct words of a comma-separated list, in order, each one of `choices`."""
    picked = tuple(dict.fromkeys(word.strip() for word in text.split(",") if word.strip()))
    unknown = [word for word in picked if word not in choices]
    if unknown or not picked:
        raise argparse.ArgumentTypeError(f"expected some of {', '.join(choices)}, got {text!r}")
    return picked


ORDERS = Option("--orders", "orders to measure, e.g. 1-9 or 3,5,7 (default 1-9)", parse=_order_list, metavar="LIST")
FORMS = Option(
    "--forms", "forms to measure (default all)", parse=functools.partial(choice_list, choices=ALL_FORMS), metavar="LIST"
)


GPU_LIST = Option(
    "--gpu",
    "where to count cost: adreno-630, mali-g52, mali-g57 (Mesa's own compilers) and spirv (scalar SPIR-V ops);"
    " default the three GPUs, or spirv alone where Mesa's compilers are not built",
    parse=target_list,
    metavar="LIST",
)
PRECISION_LIST = Option(
    "--precisions",
    "precisions to measure (default both)",
    parse=functools.partial(choice_list, choices=PRECISIONS),
    metavar="LIST",
)


class _Measured(Protocol):
    """The options the rules below read: tradeoff's and preview's."""

    lobes: int
    fit_over: str
    clamp: bool
    forms: tuple[str, ...] | None


def fit_choice(options: _Measured) -> FitChoice:
    """How the fitted forms measured are fitted."""
    return FitChoice(options.lobes, options.fit_over)


def _for_none_measured(options: _Measured, given: bool, takes: Callable[[str], bool]) -> bool:
    """Whether an option is given and no form --forms names takes it."""
    return given and options.forms is not None and not any(takes(form) for form in options.forms)


# The rules below are functions, not rules built by a function, so that they run, and are
# tested, each time they are checked.
def lobes_problem(options: _Measured) -> str | None:
    """--lobes only where the forms measured include one that takes it."""
    if _for_none_measured(options, options.lobes != LOBES_OPTION.default, LOBED_FORMS.__contains__):
        return f"--lobes is for the {' or '.join(LOBED_FORMS)} form, which --forms leaves out"
    return None


LOBES_RULE = Rule(("--lobes", "--forms"), lobes_problem)


def fit_over_problem(options: _Measured) -> str | None:
    """--fit-over only where the forms measured include a fitted one."""
    if _for_none_measured(options, options.fit_over != FIT_OVER_OPTION.default, FITTED_FORMS.__contains__):
        return f"--fit-over is for the fitted forms ({', '.join(FITTED_FORMS)}), which --forms leaves out"
    return None


FIT_OVER_RULE = Rule(("--fit-over", "--forms"), fit_over_problem)


def clamp_problem(options: _Measured) -> str | None:
    """--clamp only where the forms measured include one it applies to."""
    if _for_none_measured(options, options.clamp, lambda form: not FORM_RECORDS[form].never_negative):
        return f"--clamp is for the forms that can go negative; {', '.join(options.forms or ())} never do"
    return None


CLAMP_RULE = Rule(("--clamp", "--forms"), clamp_problem)


def budget_rule(default_orders: tuple[int, ...]) -> Rule:
    """Refuse, before any work, a measurement of many minutes (the orders, forms and
    precisions asked for together; `default_orders` where none are)."""
    return Rule(
        ("--orders", "--forms", "--precisions"),
        lambda o: measure.budget_problem(o.orders or default_orders, o.forms or ALL_FORMS, o.precisions or PRECISIONS),
    )


@dataclass(frozen=True)
class TradeoffOptions(OptionSet):
    orders: tuple[int, ...] | None = option(ORDERS)
    forms: tuple[str, ...] | None = option(FORMS)
    precisions: tuple[str, ...] | None = option(PRECISION_LIST)
    gpu: tuple[str, ...] | None = option(GPU_LIST)
    quantity: str = option(QUANTITY)
    window: str = option(WINDOW)
    prune: float = option(PRUNE)
    lobes: int = option(LOBES_OPTION)
    fit_over: str = option(FIT_OVER_OPTION)
    clamp: bool = option(CLAMP_OPTION)
    json: str | None = option(Option("--json", "also write the measurements as JSON", metavar="FILE"))
    plot: str | None = option(Option("--plot", "also draw max error against cost (PNG)", metavar="FILE.png"))
    image: ImageOptions = nested(ImageOptions)

    RULES = (budget_rule(measure.DEFAULT_ORDERS), LOBES_RULE, FIT_OVER_RULE, CLAMP_RULE)


@dataclass(frozen=True)
class TradeoffResult:
    inputs: tuple[str, ...]
    quantity: str
    truth: measure.GroundTruth
    targets: tuple[str, ...]  # where cost was counted
    variants: tuple[measure.Measured, ...]  # sorted by the first target's cost, each front marked

    def table(self) -> str:
        return measure.format_table(list(self.variants), self.truth)

    def as_dict(self) -> dict[str, object]:
        return {
            "inputs": list(self.inputs),
            "quantity": self.quantity,
            "ground_truth": self.truth.description,
            "targets": list(self.targets),
            "cost_rules": {name: TARGETS[name].rule for name in self.targets},
            "variants": [m.as_dict() for m in self.variants],
        }


def measure_tradeoff(inputs: list[str], options: TradeoffOptions) -> TradeoffResult:
    options.consistent()
    orders = options.orders or measure.DEFAULT_ORDERS
    targets = measure.chosen_targets(options.gpu)
    sets, truth = measure.load_for_measuring(inputs, options.image, options.quantity, max(orders))
    measured = measure.measure(
        sets,
        truth,
        options.quantity,
        orders,
        options.forms or ALL_FORMS,
        options.precisions or PRECISIONS,
        options.prune,
        options.window,
        targets,
        fit_choice(options),
        options.clamp,
    )
    return TradeoffResult(tuple(inputs), options.quantity, truth, targets, tuple(measured))


def tradeoff_files(result: TradeoffResult, options: TradeoffOptions) -> list[tuple[Path, str | bytes]]:
    """The --json and --plot files, in memory."""
    files: list[tuple[Path, str | bytes]] = []
    if options.json:
        files.append((Path(options.json), json.dumps(result.as_dict(), indent=2) + "\n"))
    if options.plot:
        title = " ".join(Path(p).name for p in result.inputs)
        files.append((Path(options.plot), measure.plot(list(result.variants), title)))
    return files
