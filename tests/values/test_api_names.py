"""shgen.api's lazily loaded names: each is the class its command defines, and a name it does
not have is Python's usual AttributeError, with the usual words."""

from __future__ import annotations

import pytest

from shgen import api
from shgen.commands import emit, tradeoff, validate


def test_the_option_and_result_types_are_the_commands_own() -> None:
    assert api.EmitOptions is emit.EmitOptions
    assert api.TradeoffOptions is tradeoff.TradeoffOptions
    assert api.TradeoffResult is tradeoff.TradeoffResult
    assert api.Outcome is validate.Outcome


@pytest.mark.parametrize("name", ["Bake", "emit_files", "Colours", "TradeoffOption", "outcome"])
def test_any_other_name_is_an_attribute_error(name: str) -> None:
    with pytest.raises(AttributeError) as raised:
        getattr(api, name)
    assert str(raised.value) == f"module 'shgen.api' has no attribute {name!r}"
    assert not hasattr(api, name)
