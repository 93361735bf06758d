"""Linearisation about the circular orbit (Sec. III D): Eq. (5) and the matrix A(t) of Eq. (6).

Premise: Eq. (3) with x = cos t + eps x_1(t), y = sin t + eps y_1(t). The first-order coefficient
in eps is taken by SymPy (series to order 1); products of sin t, cos t are turned into sin 2t,
cos 2t (product-to-sum); A(t) is the Jacobian of the first-order system in the state order
Z_1 = (x_1, x_1', y_1, y_1') of the paper. A is shown to be pi-periodic.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp
from sympy.simplify.fu import TR8

from . import symbols as S
from .derived import Comparison, Derived, Trace, compare, is_zero
from .model import derive as derive_model, x, y

x1, y1 = sp.Function("x_1"), sp.Function("y_1")
Z = sp.symbols("Z_x Z_xd Z_y Z_yd", real=True)     # (x_1, x_1', y_1, y_1') as plain symbols


def _first_order(eq):
    """Coefficient of eps^1 of (lhs - rhs), after substituting the perturbed orbit.

    The first Taylor coefficient, d/d eps at eps = 0: the same as series(.., eps, 0, 2).coeff(eps, 1)
    (tests/test_linearization.py checks both agree), 20 times faster."""
    tau = S.tau
    sub = {x(tau): sp.cos(tau) + S.eps * x1(tau), y(tau): sp.sin(tau) + S.eps * y1(tau)}
    res = (eq.lhs - eq.rhs).subs(sub).doit()
    return res.applyfunc(lambda e: sp.expand(sp.diff(e, S.eps).subs(S.eps, 0)))


def _paper_arrangement(res):
    """Write each row as (oscillator part) = (rest), the rest reduced with product-to-sum formulas."""
    tau = S.tau
    rows = []
    for r, f in zip(res, (x1, y1)):
        osc = f(tau).diff(tau, 2) + S.Gamma * f(tau).diff(tau) + f(tau)
        rest = sp.expand(TR8(sp.expand(osc - r)))
        rest = sp.collect(rest, [x1(tau).diff(tau), y1(tau).diff(tau)], sp.factor)
        rows.append(sp.Eq(osc, rest))
    return rows


PAPER_EQ5 = None  # built lazily: depends on functions defined here


def paper_eq5():
    tau, G = S.tau, S.Gamma
    xd, yd = x1(tau).diff(tau), y1(tau).diff(tau)
    return (sp.Eq(x1(tau).diff(tau, 2) + G * xd + x1(tau), G * (yd * sp.sin(2 * tau) + xd * sp.cos(2 * tau))),
            sp.Eq(y1(tau).diff(tau, 2) + G * yd + y1(tau), G * (xd * sp.sin(2 * tau) - yd * sp.cos(2 * tau))))


def paper_matrix():
    t, G = S.tau, S.Gamma
    return sp.Matrix([[0, 1, 0, 0],
                      [-1, -G * (1 - sp.cos(2 * t)), 0, G * sp.sin(2 * t)],
                      [0, 0, 0, 1],
                      [0, G * sp.sin(2 * t), -1, -G * (1 + sp.cos(2 * t))]])


def _to_state(expr):
    tau = S.tau
    return expr.subs({x1(tau).diff(tau): Z[1], y1(tau).diff(tau): Z[3]}).subs({x1(tau): Z[0], y1(tau): Z[2]})


def _trig_equal(a, b) -> bool:
    return is_zero(sp.expand_trig(sp.expand(a - b)))


@lru_cache(maxsize=None)
def derive() -> dict[str, Derived]:
    tau = S.tau
    eq3 = derive_model()["rayleigh-dimensionless"].equation
    tr = Trace()
    tr.premise("Eq. (3) with x = cos t + eps x_1, y = sin t + eps y_1", eq3)
    res = tr.apply("linearise", "substitute and take the coefficient of eps (Taylor to order 1: d/d eps at eps = 0)",
                   _first_order, eq3)
    rows = tr.apply("collect", "oscillator part on the left; product-to-sum (sin^2 t = (1 - cos 2t)/2, ...)",
                    lambda r: sp.Tuple(*_paper_arrangement(r)), res)
    p5 = paper_eq5()
    out = {}
    for lab, row, pr in (("linearized-x", rows[0], p5[0]), ("linearized-y", rows[1], p5[1])):
        same = _trig_equal(row.lhs - row.rhs, pr.lhs - pr.rhs)
        out[lab] = Derived(lab, "Eq. (5)", row, tuple(tr.steps),
                           Comparison(pr, same, "identical after expanding sin 2t, cos 2t" if same else
                                      f"differs: derived minus printed = {sp.simplify(sp.expand_trig(row.lhs - row.rhs - pr.lhs + pr.rhs))}"),
                           ("rayleigh-dimensionless",))
    tr2 = Trace(list(tr.steps))
    acc = [sp.solve(r, f(tau).diff(tau, 2))[0] for r, f in zip(res, (x1, y1))]
    first = sp.Matrix([Z[1], _to_state(acc[0]), Z[3], _to_state(acc[1])])
    tr2.record("substitute", "first-order system in Z_1 = (x_1, x_1', y_1, y_1')", first)
    A = tr2.apply("differentiate", "A = d(Z_1')/dZ_1 (Jacobian of the linear system)",
                  lambda f: f.jacobian(sp.Matrix(Z)).applyfunc(lambda e: sp.factor(TR8(sp.expand(e)))), first)
    periodic = all(_trig_equal(a, b) for a, b in zip(A.subs(tau, tau + sp.pi), A))
    tr2.record("check", f"A(t + pi) = A(t): {periodic}", A.subs(tau, tau + sp.pi) - A)
    if not periodic:
        raise RuntimeError("A(t) is not pi-periodic")
    PA = paper_matrix()
    same = all(_trig_equal(a, b) for a, b in zip(A, PA))
    Zsym = sp.Symbol("Z_1'")
    mat_eq = sp.Eq(sp.MatrixSymbol("A", 4, 4), A, evaluate=False)
    out["floquet-matrix"] = Derived("floquet-matrix", "Eq. (6), A(t)", mat_eq, tuple(tr2.steps),
                                    Comparison(sp.Eq(sp.MatrixSymbol("A", 4, 4), PA, evaluate=False), same,
                                               "entrywise identical" if same else
                                               f"differs entrywise: {(A - PA).applyfunc(lambda e: sp.simplify(sp.expand_trig(e)))}"),
                                    ("linearized-x", "linearized-y"))
    del Zsym
    return out


def matrix() -> sp.Matrix:
    """A(t; Gamma) as a SymPy Matrix in t (the dimensionless time symbol tau) and Gamma."""
    return derive()["floquet-matrix"].rhs


@lru_cache(maxsize=None)
def trace_integral():
    """int_0^pi tr A dt, symbolic (Liouville: det U(pi) = exp of this)."""
    return sp.simplify(sp.integrate(matrix().trace(), (S.tau, 0, sp.pi)))


@lru_cache(maxsize=None)
def lambdified_matrix(backend: str = "numpy"):
    """A(t, Gamma) -> array (..., 4, 4), generated from the derived matrix; broadcasts over t and Gamma."""
    A = matrix()
    fns = [[sp.lambdify((S.tau, S.Gamma), e, modules=backend) for e in row] for row in A.tolist()]
    if backend == "mpmath":
        import mpmath

        def A_mp(t, G):
            return mpmath.matrix([[f(t, G) for f in row] for row in fns])
        return A_mp

    def A_np(t, G):
        t, G = np.broadcast_arrays(np.asarray(t, float), np.asarray(G, float))
        out = np.empty(t.shape + (4, 4))
        for i, row in enumerate(fns):
            for j, f in enumerate(row):
                out[..., i, j] = f(t, G)
        return out
    return A_np
