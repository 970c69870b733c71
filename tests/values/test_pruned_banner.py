"""The banner line that says which coefficients --prune dropped: each as l,m (the conventions'
index l(l+1)+m read back), separated by single spaces."""

from __future__ import annotations

import numpy as np
import pytest

import shgen


@pytest.mark.parametrize(
    ("tiny", "names"),
    [((4, 7), "2,-2 2,1"), ((1, 8), "1,-1 2,2"), ((3,), "1,1"), ((2, 5, 6), "1,0 2,-1 2,0")],
)
def test_the_dropped_coefficients_are_named_by_band_and_order(tiny: tuple[int, ...], names: str) -> None:
    values = np.tile(np.array([[2.0, 1.5, 1.0]]), (9, 1)) * np.linspace(1.0, 0.2, 9)[:, None]
    values[list(tiny)] = 1e-7
    text = shgen.emit(values, lang="glsl", prune=1e-3)
    lines = [line for line in text.splitlines() if "Pruned" in line]
    assert len(lines) == 1
    assert lines[0].startswith(f"// Pruned {len(tiny)} of 9 coefficients (l,m: {names}) below 0.001 of the maximum;")
