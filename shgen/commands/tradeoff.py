"""`shgen tradeoff`: every variant's cost and accuracy on the user's map, as a table, JSON and
a plot."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from shgen import tradeoff
from shgen.forms import FORMS, PRECISIONS
from shgen.options import TradeoffOptions


@dataclass(frozen=True)
class TradeoffResult:
    inputs: tuple[str, ...]
    quantity: str
    truth: tradeoff.GroundTruth
    variants: tuple[tradeoff.Measured, ...]  # sorted by cost, the Pareto front marked

    def table(self) -> str:
        return tradeoff.format_table(list(self.variants), self.truth)

    def as_dict(self) -> dict[str, object]:
        return {
            "inputs": list(self.inputs),
            "quantity": self.quantity,
            "ground_truth": self.truth.description,
            "cost_rule": tradeoff.COST_RULE,
            "variants": [m.as_dict() for m in self.variants],
        }


def measure_tradeoff(inputs: list[str], options: TradeoffOptions) -> TradeoffResult:
    orders = options.orders or tradeoff.DEFAULT_ORDERS
    coefficients, truth = tradeoff.load_for_measuring(inputs, options.image, options.quantity, max(orders))
    measured = tradeoff.measure(
        coefficients,
        truth,
        options.quantity,
        orders,
        options.forms or FORMS,
        options.precisions or PRECISIONS,
        options.prune,
        options.window,
    )
    return TradeoffResult(tuple(inputs), options.quantity, truth, tuple(measured))


def tradeoff_files(result: TradeoffResult, options: TradeoffOptions) -> list[tuple[Path, str | bytes]]:
    """The --json and --plot files, in memory."""
    files: list[tuple[Path, str | bytes]] = []
    if options.json:
        files.append((Path(options.json), json.dumps(result.as_dict(), indent=2) + "\n"))
    if options.plot:
        title = " ".join(Path(p).name for p in result.inputs)
        files.append((Path(options.plot), tradeoff.plot(list(result.variants), title)))
    return files
