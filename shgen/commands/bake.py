"""`shgen bake`: radiance coefficients to a JSON file."""

from __future__ import annotations

from pathlib import Path

from shgen.atomic import Output, check_outputs, write_files
from shgen.coefficients import coefficient_file_text
from shgen.inputs import load_coefficients
from shgen.options import BakeOptions


def run_bake(inputs: list[str], output: str, options: BakeOptions) -> int:
    check_outputs([Output(Path(output), "-o", (".json",))], inputs)
    coefficients = load_coefficients(inputs, options.order, options.image)
    write_files([(Path(output), coefficient_file_text(coefficients))])
    return 0
