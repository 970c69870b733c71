"""Every form on coefficient sets with holes: bands missing, only the sine (or only the cosine)
half of an m, a lone top term, nothing at all, one colour. Pruning and real maps make such
sets; each form must skip exactly what is absent and keep everything else. Checked against the
reference's basis, built in float64 through the expression interpreter and executed in GLSL and
Metal from coefficient files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import reference

import shgen
from shgen.expr import Node, interpret, width
from shgen.languages import LANGUAGES
from shgen.model import Variant, build

ORDER = 4
FORMS = ("folded", "packed", "recurrence")
NORMALS = reference.check_normals(64)


def _pattern(terms: list[tuple[int, int]], seed: int, grey: bool = False, order: int = ORDER) -> np.ndarray:
    rng = np.random.default_rng(seed)
    values = np.zeros((order * order, 3))
    for l, m in terms:
        values[reference.flat(l, m)] = rng.uniform(0.2, 1.0, 3) * rng.choice([-1.0, 1.0], 3)
    if grey:  # one colour: every coefficient the same multiple of (1, 0.5, 0.25)
        values = values[:, :1] * np.array([[1.0, 0.5, 0.25]])
    return values


PATTERNS = {
    "sines_only": _pattern([(0, 0), (2, -2), (3, -2), (3, -1), (1, -1)], 1),
    "cosines_only": _pattern([(0, 0), (3, 1), (2, 2), (3, 3)], 2),
    "no_m1": _pattern([(0, 0), (2, 0), (2, 2), (3, -2), (3, 3)], 3),
    "only_m0_gap": _pattern([(0, 0), (3, 0)], 4),
    "lone_top_sine": _pattern([(3, -3)], 5),
    "band_zero": _pattern([(0, 0)], 6),
    "nothing": _pattern([], 7),
    "grey": _pattern([(l, m) for l in range(ORDER) for m in range(-l, l + 1)], 8, grey=True),
    "grey_sparse": _pattern([(1, -1), (2, 1), (3, -2)], 9, grey=True),
    "white": _pattern([(l, m) for l in range(ORDER) for m in range(-l, l + 1)], 10, grey=True)[:, [0, 0, 0]],
    # every m with two bands or more, so that each m's sum is a temporary, none a constant
    "no_top_sectoral": _pattern([(l, m) for l in range(ORDER) for m in range(-l, l + 1) if abs(m) < 3], 11),
    # order 3 is packed in the engines' layout, whose x^2 - y^2 vector only Y22 fills
    "order3_no_y22": _pattern([(0, 0), (1, 1), (2, -2), (2, 0), (2, 1)], 12, order=3),
    "order3_band_zero": _pattern([(0, 0)], 13, order=3),
    "order3_y22_only": _pattern([(2, 2)], 14, order=3),
}


def _order(values: np.ndarray) -> int:
    return int(np.sqrt(len(values)))


def _expected(values: np.ndarray) -> np.ndarray:
    return reference.real_sh(_order(values), NORMALS) @ values


def _tolerance(values: np.ndarray) -> float:
    """The emitted constants are float32, each off by up to 2^-24 of itself, and the folded
    forms gather several terms into one monomial's constant (z^2 = 1 - x^2 - y^2 makes them
    cancel), so a few units of that times the largest sum of the terms' magnitudes."""
    return 8 * 2.0**-24 * float((np.abs(reference.real_sh(_order(values), NORMALS)) @ np.abs(values)).max())


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("pattern", PATTERNS)
def test_each_form_sums_exactly_the_terms_present(pattern: str, form: str) -> None:
    values = PATTERNS[pattern]
    built = build(values, Variant("sky", form, "high"))
    widths: list[tuple[int, int, Node]] = []
    result = interpret(built.function, NORMALS, observe=lambda node, v: widths.append((width(node), v.shape[-1], node)))
    assert all(declared == computed for declared, computed, _ in widths), [w for w in widths if w[0] != w[1]][:1]
    assert np.all(np.abs(result - _expected(values)) <= _tolerance(values)), pattern
    assert np.array_equal(built.target, values)


def _coefficient_file(folder: Path, name: str, values: np.ndarray) -> Path:
    path = folder / f"{name}.json"
    path.write_text(json.dumps({"order": _order(values), "coefficients": values.tolist()}))
    return path


@pytest.mark.parametrize("lang", ["glsl", "metal"])
def test_each_form_executes_the_terms_present(tmp_path, lang: str) -> None:
    batch, expected = [], []
    for number, (pattern, values) in enumerate(PATTERNS.items()):
        source = _coefficient_file(tmp_path, pattern, values)
        for form in FORMS:
            name = f"s{number}{form[0]}"
            output = tmp_path / f"{name}{LANGUAGES[lang].extensions[0]}"
            shgen.emit(source, output=output, lang=lang, form=form, quantity="sky", name=name)
            constants = None
            if form == "packed":
                document = json.loads(output.with_name(output.name + ".json").read_text())
                constants = np.array([vector["value"] for vector in document["vectors"]]).reshape(-1, 4)
            batch.append((output.read_text(), name, constants))
            expected.append((f"{pattern} {form}", _expected(values), max(1.0, float(np.abs(values).max()))))
    # GL: the packed snippets one per program (several uniform arrays compile slowly on llvmpipe)
    groups = [batch] if lang == "metal" else [[item for item in batch if item[2] is None]]
    if lang != "metal":
        groups += [[item] for item in batch if item[2] is not None]
    outputs = {}
    for group in groups:
        for (_, name, _), output in zip(group, LANGUAGES[lang].run_batch(group, NORMALS), strict=True):
            outputs[name] = output
    for (_, name, _), (label, wanted, size) in zip(batch, expected, strict=True):
        assert np.abs(outputs[name][: len(NORMALS)] - wanted).max() <= 2e-6 * size, label
