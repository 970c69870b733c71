"""Radiance-coefficient sets and the JSON coefficient file that `shgen bake` writes."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from shgen.basis import MAX_ORDER
from shgen.errors import ShgenError
from shgen.version import __version__

CONVENTIONS = (
    "shgen CONVENTIONS.md: right-handed +Y up; real orthonormal SH, no Condon-Shortley phase,"
    " polar axis z, index l(l+1)+m; radiance coefficients L_lm = integral L(w) Y_lm(w) dw"
)


@dataclass(frozen=True)
class SourceFile:
    path: str  # as the user gave it
    sha256: str


@dataclass(frozen=True)
class CoefficientSet:
    """Radiance coefficients L_lm, (order*order, 3), and where they came from."""

    order: int
    values: np.ndarray
    sources: tuple[SourceFile, ...]
    details: dict[str, object] = field(default_factory=dict)

    def truncated(self, order: int) -> CoefficientSet:
        if order > self.order:
            raise ShgenError(f"order {order} asked for, but the coefficients only go up to order {self.order}")
        return CoefficientSet(order, self.values[: order * order], self.sources, self.details)

    def renamed(self, paths: list[str], digests: list[str]) -> CoefficientSet:
        """The same values, from these input files."""
        sources = tuple(SourceFile(p, d) for p, d in zip(paths, digests, strict=True))
        return CoefficientSet(self.order, self.values, sources, self.details)


def _format_number(value: float) -> str:
    return repr(float(value))  # shortest text that reads back as the same double


def coefficient_file_text(coefficients: CoefficientSet) -> str:
    """Deterministic JSON, one coefficient per line, every double written exactly."""
    header = {
        "shgen": __version__,
        "conventions": CONVENTIONS,
        "sources": [{"path": s.path, "sha256": s.sha256} for s in coefficients.sources],
        **coefficients.details,
        "order": coefficients.order,
    }
    rows = ",\n".join("    [" + ", ".join(_format_number(v) for v in row) + "]" for row in coefficients.values)
    entries = [f"  {json.dumps(key)}: {json.dumps(value)}" for key, value in header.items()]
    entries.append(f'  "coefficients": [\n{rows}\n  ]')
    return "{\n" + ",\n".join(entries) + "\n}\n"


def read_coefficient_file(path: Path, sha256: str, given_as: str) -> CoefficientSet:
    where = given_as
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as error:
        raise ShgenError(f"{where}: cannot read coefficient file: {error}") from None
    except json.JSONDecodeError as error:
        raise ShgenError(f"{where}: not valid JSON: {error.msg} at line {error.lineno}") from None
    except RecursionError:
        raise ShgenError(f"{where}: not a coefficient file: the JSON is nested too deeply") from None
    if not isinstance(document, dict):
        raise ShgenError(f"{where}: a coefficient file is a JSON object with 'order' and 'coefficients'")
    order = document.get("order")
    if isinstance(order, bool) or not isinstance(order, int) or not 1 <= order <= MAX_ORDER:
        raise ShgenError(f"{where}: 'order' must be an integer from 1 to {MAX_ORDER}, got {order!r}")
    rows = document.get("coefficients")
    if not isinstance(rows, list) or len(rows) != order * order:
        count = len(rows) if isinstance(rows, list) else "no"
        raise ShgenError(f"{where}: order {order} needs {order * order} coefficients, found {count}")
    for index, row in enumerate(rows):
        if (
            not isinstance(row, list)
            or len(row) != 3
            or not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in row)
        ):
            raise ShgenError(f"{where}: coefficient {index} must be three finite numbers [r, g, b], got {row!r}")
    values = np.array(rows, dtype=np.float64)
    return CoefficientSet(order, values, (SourceFile(given_as, sha256),), {"layout": "coefficients"})
