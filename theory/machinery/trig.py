"""Small trigonometric reductions shared by the derivations (cheaper than trigsimp, and exact)."""
from __future__ import annotations

import sympy as sp


def reduce_sin_powers(expr, angle):
    """Expand a polynomial in sin(angle), cos(angle) and rewrite sin^k with sin^2 = 1 - cos^2.

    The result is the unique form with sin of degree <= 1, so two expressions are equal exactly
    when their reductions are identical.
    """
    e = sp.expand(expr)
    s = sp.sin(angle)
    return sp.expand(e.replace(lambda q: q.is_Pow and q.base == s and q.exp.is_Integer and q.exp >= 2,
                               lambda q: s ** (q.exp % 2) * (1 - sp.cos(angle) ** 2) ** (q.exp // 2)))
