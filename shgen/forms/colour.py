"""The last step of every form: a one-channel result times the map's colour."""

from __future__ import annotations

import numpy as np

from shgen.expr import Const, Construct, Let, Mul, Node, Ref
from shgen.forms.prepare import Prepared


def apply_colour(prepared: Prepared, lets: list[Let], result: Node) -> Node:
    """RGB results pass through; a grey one is multiplied by the colour, or splatted for free
    when the colour is white."""
    if prepared.colour is None:
        return result
    if all(np.float32(c) == 1.0 for c in prepared.colour):
        lets.append(Let("grey", result))
        grey = Ref("grey", 1)
        return Construct((grey, grey, grey))
    return Mul(Const(prepared.colour), result)
