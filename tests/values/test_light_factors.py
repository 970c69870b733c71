"""What a compact light's irradiance at normal incidence is multiplied by for each quantity,
from docs/conventions.md: E for irradiance, E / pi for radiance, nothing for the sky field."""

from __future__ import annotations

import math

import pytest

from shgen.kernels import compact_light_factor


def test_each_quantity_takes_its_share_of_a_light() -> None:
    assert compact_light_factor("irradiance") == 1.0
    assert compact_light_factor("radiance") == 1.0 / math.pi
    assert compact_light_factor("sky") == 0.0


def test_an_unknown_quantity_is_named() -> None:
    with pytest.raises(ValueError) as refused:
        compact_light_factor("glow")
    assert str(refused.value) == "unknown quantity 'glow'; expected one of radiance, irradiance, sky"
