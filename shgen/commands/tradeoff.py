"""`shgen tradeoff`: every variant's cost and accuracy on the user's map, as a table, JSON and
a plot."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from shgen import tradeoff
from shgen.atomic import Output, check_outputs, write_files
from shgen.forms import FORMS, PRECISIONS
from shgen.options import TradeoffOptions


def run_tradeoff(inputs: list[str], options: TradeoffOptions) -> int:
    planned = [Output(Path(options.json), "--json", (".json",))] if options.json else []
    planned += [Output(Path(options.plot), "--plot", (".png",))] if options.plot else []
    check_outputs(planned, inputs)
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
    sys.stdout.write(tradeoff.format_table(measured, truth))
    outputs: list[tuple[Path, str | bytes]] = []
    if options.json:
        document = {
            "inputs": list(inputs),
            "quantity": options.quantity,
            "ground_truth": truth.description,
            "cost_rule": tradeoff.COST_RULE,
            "variants": [m.as_dict() for m in measured],
        }
        outputs.append((Path(options.json), json.dumps(document, indent=2) + "\n"))
    if options.plot:
        outputs.append((Path(options.plot), tradeoff.plot(measured, " ".join(Path(p).name for p in inputs))))
    write_files(outputs)
    return 0
