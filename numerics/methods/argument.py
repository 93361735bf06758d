"""Counting the zeros of an analytic function in a rectangle by the argument principle.

    N = (1/2 pi) * (total change of arg f along the boundary, counter-clockwise)

for f analytic inside and on the rectangle [re_min, re_max] x [im_min, im_max] without zeros on it.
The boundary is sampled adaptively: a segment is bisected until the argument of f changes by less
than `max_step` between its end points, so that every increment is the principal value of the true
change (a zero close to a segment turns the argument fast there, which forces the bisection). The winding number must come out
within `tolerance` of an integer, else `ArgumentPrincipleError` (a zero on or very near the contour,
or f not analytic there).

Why hand-written: SciPy and mpmath have no zero counter for an analytic function in a region (mpmath's
`polyroots` and SciPy's `roots` are for polynomials only, and the characteristic functions here are
transcendental: exponentials and memory integrals). The method is the standard one (e.g. Delves &
Lyness, Math. Comp. 21 (1967) 543; Kravanja & Van Barel, LNM 1727 (2000)).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np


class ArgumentPrincipleError(RuntimeError):
    """The winding number could not be determined (a zero on or near the contour, a pole, a bad f)."""


@dataclass(frozen=True)
class ZeroCount:
    """Zeros of f in the rectangle: `count`, the raw winding number, and the evaluations it took."""

    count: int
    winding: float
    evaluations: int
    box: tuple


def _edges(box, n, max_spacing):
    a, b, c, d = box
    corners = [complex(a, c), complex(b, c), complex(b, d), complex(a, d), complex(a, c)]
    out = []
    for z0, z1 in zip(corners[:-1], corners[1:]):
        k = n if max_spacing is None else max(n, int(math.ceil(abs(z1 - z0) / max_spacing)))
        out.append(z0 + (z1 - z0) * np.linspace(0.0, 1.0, k, endpoint=False))
    out.append(np.array([corners[0]]))
    return np.concatenate(out)


def count_zeros(f: Callable, box, n_initial: int = 64, max_step: float = 0.5, max_points: int = 400000,
                tolerance: float = 0.05, max_spacing: float | None = None, vectorised: bool = False) -> ZeroCount:
    """Number of zeros of the analytic f in box = (re_min, re_max, im_min, im_max), with multiplicity.

    f maps a complex number to a complex number. The first sampling has `n_initial` points per edge,
    and points at most `max_spacing` apart where given: the bisection cannot see a full turn of the
    argument between two samples, so a function that turns fast along the contour (exp(-lambda tau)
    turns by tau per unit of Im lambda) needs max_spacing < max_step/(its rate). Raises
    ArgumentPrincipleError when f vanishes on the contour or the winding number is not an integer.
    vectorised: f also takes an array of points (the first sampling is then one call).
    """
    a, b, c, d = (float(v) for v in box)
    if not (a < b and c < d) or not all(math.isfinite(v) for v in (a, b, c, d)):
        raise ValueError(f"box={box!r}: allowed: (re_min, re_max, im_min, im_max) with re_min < re_max, "
                         "im_min < im_max, all finite")
    zs = list(_edges((a, b, c, d), max(4, int(n_initial)), max_spacing))
    if vectorised:
        vals = [complex(v) for v in np.asarray(f(np.array(zs)), complex)]
    else:
        vals = [complex(f(z)) for z in zs]
    evaluations = len(vals)
    scale = max(abs(v) for v in vals)
    if not math.isfinite(scale) or scale == 0:
        raise ArgumentPrincipleError(f"f is zero or not finite on the contour of {box}")
    total = 0.0
    k = 0
    # walk the closed polygon; bisect any segment whose argument step is too large
    while k < len(zs) - 1:
        v0, v1 = vals[k], vals[k + 1]
        if v0 == 0 or v1 == 0 or not (math.isfinite(abs(v0)) and math.isfinite(abs(v1))):
            raise ArgumentPrincipleError(f"f vanishes or is not finite on the contour near {zs[k]}")
        step = math.atan2((v1 / v0).imag, (v1 / v0).real)
        if abs(step) > max_step:
            if len(zs) >= max_points:
                raise ArgumentPrincipleError(f"contour of {box} needs more than {max_points} points near {zs[k]}: "
                                             "a zero on or very close to the contour")
            zm = 0.5 * (zs[k] + zs[k + 1])
            zs.insert(k + 1, zm)
            vals.insert(k + 1, complex(f(zm)))
            evaluations += 1
            continue
        total += step
        k += 1
    winding = total / (2 * math.pi)
    count = int(round(winding))
    if abs(winding - count) > tolerance or count < 0:
        raise ArgumentPrincipleError(f"winding number {winding:.4f} on {box} is not a non-negative integer")
    return ZeroCount(count, winding, evaluations, (a, b, c, d))
