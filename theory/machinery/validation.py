"""Checks of user-supplied numbers. A bad value raises ParameterError with one line:
the parameter, its value, and what is allowed. Strings are never sympified or evaluated."""
from __future__ import annotations

import math
import numbers


class ParameterError(ValueError):
    """A parameter value outside what the model allows."""


class ModelError(ValueError):
    """A model that the pipeline cannot take, with one line naming the part that is wrong."""


def finite_real(name: str, value, *, positive: bool = False, nonnegative: bool = False,
                unit: str = "") -> float:
    """Return `value` as a float after checking it is a finite real number (and its sign)."""
    what = "a finite real number"
    if positive:
        what = "a finite number > 0"
    elif nonnegative:
        what = "a finite number >= 0"
    if unit:
        what += f" ({unit})"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name}={value!r}: not a number; allowed: {what}")
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0) or (nonnegative and v < 0):
        raise ParameterError(f"{name}={value!r}: allowed: {what}")
    return v


def parse_number(name: str, text: str, **kw) -> float:
    """Parse a number typed by a user with float() only, then check it like `finite_real`."""
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}={text!r}: not a number; allowed: "
                             f"{'a finite number > 0' if kw.get('positive') else 'a finite real number'}") from None
    return finite_real(name, v, **kw)
