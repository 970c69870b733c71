"""The basis's order limits, word for word (MAX_ORDER = 101: degree 100, as the help says)."""

from __future__ import annotations

import pytest

from shgen.basis import MAX_ORDER, check_order


def test_the_order_limits_word_for_word() -> None:
    assert MAX_ORDER == 101
    with pytest.raises(ValueError) as high:
        check_order(102)
    assert str(high.value) == "order 102 is beyond the supported maximum of 101 (degree 100)"
    with pytest.raises(ValueError) as low:
        check_order(0)
    assert str(low.value) == "order must be at least 1, got 0"
    check_order(1)
    check_order(101)
