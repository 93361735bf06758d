"""Dimensional analysis of the dimensional equations, on sympy.physics.units' SI dimension system.

`dimension_of(expr)` walks the expression: the terms of a sum must share one dimension, the
argument of a function (Bessel, exp, trig) must be dimensionless, products add exponents. It
raises DimensionMismatch naming the offending term instead of guessing.
"""
from __future__ import annotations

import sympy as sp
from sympy.physics.units import Dimension, length, mass, time, force, velocity
from sympy.physics.units.systems.si import dimsys_SI

from rayleigh_walker.theory.machinery import symbols as S

#: dimensions of the paper's dimensional symbols (h is a surface height, C a force)
DIMENSIONS = {
    S.t: time, S.omega: 1 / time, S.T_V: time, S.V_0: velocity, S.V: velocity,
    S.k_F: 1 / length, S.T_F: time, S.h_0: length, S.C: force, S.mu_0: mass / time,
    S.gamma_0: mass / time, S.m: mass, S.kappa: mass / time**2,
    S.F_wave: force, S.F_p: force, S.h: length, S.z: 1,
}


class DimensionMismatch(ValueError):
    pass


def _deps(dim: Dimension) -> dict:
    return {str(k.name): v for k, v in dimsys_SI.get_dimensional_dependencies(dim).items()}


def dimension_of(expr, dims=None) -> dict:
    """The SI dimension of `expr` as {base dimension: exponent} ({} = dimensionless)."""
    dims = DIMENSIONS if dims is None else dims
    expr = sp.sympify(expr)
    if expr.is_Number or expr in (sp.pi, sp.E, sp.I):
        return {}
    if expr in dims:                  # symbols, and applied functions such as X(t)
        return _deps(dims[expr])
    if expr.is_Symbol:
        if expr not in dims:
            raise DimensionMismatch(f"symbol {expr} has no declared dimension")
        return _deps(dims[expr])
    if isinstance(expr, sp.Derivative):
        d = dict(dimension_of(expr.expr, dims))
        for var, n in expr.variable_count:
            for k, v in dimension_of(var, dims).items():
                d[k] = d.get(k, 0) - n * v
        return {k: v for k, v in d.items() if v != 0}
    if expr.is_Add:
        first = dimension_of(expr.args[0], dims)
        for term in expr.args[1:]:
            if dimension_of(term, dims) != first:
                raise DimensionMismatch(
                    f"terms {sp.sstr(expr.args[0])} and {sp.sstr(term)} have different dimensions")
        return first
    if expr.is_Mul:
        d: dict = {}
        for f in expr.args:
            for k, v in dimension_of(f, dims).items():
                d[k] = d.get(k, 0) + v
        return {k: v for k, v in d.items() if v != 0}
    if expr.is_Pow:
        base, ex = expr.args
        if dimension_of(ex, dims):
            raise DimensionMismatch(f"exponent {ex} is not dimensionless")
        bd = dimension_of(base, dims)
        if bd and not ex.is_Rational:
            raise DimensionMismatch(f"dimensional base {base} raised to non-rational {ex}")
        return {k: v * ex for k, v in bd.items()}
    if isinstance(expr, sp.Function) or isinstance(expr, sp.besselj):
        for a in expr.args:
            if a.is_Integer:        # Bessel order
                continue
            if dimension_of(a, dims):
                raise DimensionMismatch(f"argument {sp.sstr(a)} of {expr.func} is not dimensionless")
        if isinstance(expr, sp.core.function.AppliedUndef):
            raise DimensionMismatch(f"function {expr} has no declared dimension")
        return {}
    raise DimensionMismatch(f"cannot assign a dimension to {sp.sstr(expr)}")


def check_equation(eq: sp.Eq, dims=None) -> dict:
    """Check both sides of `eq` (scalar or Matrix) share a dimension; return it."""
    lhs, rhs = eq.lhs, eq.rhs
    pairs = zip(lhs, rhs) if isinstance(lhs, sp.MatrixBase) else [(lhs, rhs)]
    out = None
    for a, b in pairs:
        da, db = dimension_of(a, dims), dimension_of(b, dims)
        if da != db:
            raise DimensionMismatch(f"{sp.sstr(a)} has dimension {da} but {sp.sstr(b)} has {db}")
        out = da
    return out


def is_consistent(eq: sp.Eq, dims=None) -> tuple[bool, str]:
    try:
        d = check_equation(eq, dims)
    except DimensionMismatch as err:
        return False, str(err)
    return True, f"both sides: {d or 'dimensionless'}"
