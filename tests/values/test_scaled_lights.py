"""A medium-precision body bright enough to be scaled into half's range, with a light taken out
of the map: the light's term is scaled with the body and the result scaled back, so the snippet
still lights as the coefficients and the light say (validate's reference, written from the
published formulas, judges it), in each quantity that has a light term."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import shgen


@pytest.mark.parametrize("quantity", ["irradiance", "radiance"])
def test_a_scaled_medium_body_scales_its_light_too(tmp_path: Path, quantity: str) -> None:
    values = np.zeros((9, 3))
    values[0], values[2], values[4] = [60000.0, 50000.0, 40000.0], [9000.0, 8000.0, 7000.0], [3000.0, 2000.0, 1000.0]
    document = {
        "order": 3,
        "coefficients": values.tolist(),
        "lights": [{"direction": [0.3, 0.9, 0.3], "irradiance": [90000.0, 80000.0, 70000.0]}],
    }
    source = tmp_path / "bright.json"
    source.write_text(json.dumps(document))
    snippet = tmp_path / "bright.glsl"
    text = shgen.emit(source, lang="glsl", precision="medium", quantity=quantity, output=snippet)
    scaled = re.search(r"The body evaluates 2\^(\d+) times less", text)
    assert scaled is not None and int(scaled.group(1)) > 0
    outcome = shgen.validate(snippet)
    assert outcome.ok, outcome.problem
    assert outcome.max_deviation < 2e-3
