"""Pipeline step 3: the linearisation about a circular orbit in the inertial frame (the paper's Eq. (5), (6)).

Premise: the model with x = x_0(t) + eps x_1(t), y = y_0(t) + eps y_1(t) about the circle
x_0 = R cos(Omega t), y_0 = s R sin(Omega t). The first order in eps is the Jacobian of a along the
circle. Each row is written as the paper writes Eq. (5): the autonomous part (the mean over a
period of each coefficient, after product-to-sum) on the left, the periodic part on the right. The
matrix A(t) of Z_1' = A Z_1 is in the paper's state order Z_1 = (x_1, x_1', y_1, y_1'); it has period
pi/Omega, shown symbolically. Delay models are linearised in the co-rotating frame only (`corotating`).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from rayleigh_walker.theory.machinery.evaluate import matrix_4x4
from sympy.simplify.fu import TR8

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Comparison, Derived, Trace, is_zero
from rayleigh_walker.theory.models.planar import ModelError, PlanarModel
from rayleigh_walker.theory.steps.symmetry import equivariance

tau, R, V, Omega = S.tau, S.R, S.V, S.Omega
x1, y1 = S.x1, S.y1
Z = sp.symbols("Z_x Z_xd Z_y Z_yd", real=True)     # (x_1, x_1', y_1, y_1') as plain symbols


def circle(sense: int):
    """(x_0, y_0, x_0', y_0') of the circle of radius R and frequency Omega in sense s, phase 0."""
    c, s_ = sp.cos(Omega * tau), sp.sin(Omega * tau)
    return R * c, sense * R * s_, -R * Omega * s_, sense * R * Omega * c


def _reduce(e):
    """Product-to-sum, expanded: the unique form in cos(k Omega t), sin(k Omega t)."""
    return sp.expand(TR8(sp.expand(e)))


def _split(e):
    """(mean over a period, periodic part) of a reduced coefficient."""
    e = _reduce(e)
    mean = sp.Add(*[t for t in sp.Add.make_args(e) if not t.has(tau)])
    return mean, sp.expand(e - mean)


@lru_cache(maxsize=None)
def jacobian(model: PlanarModel, sense: int, reduce: bool = True) -> sp.Matrix:
    """d a/d(x, y, v_x, v_y) along the circle (R, Omega = V/R, sense); with reduce, entries reduced to
    harmonics of Omega t (product-to-sum: for display and comparison; generated code does not need it)."""
    if model.has_delay:
        raise ModelError(f"model {model.name!r} has a delay: its linearisation is the co-rotating one (corotating)")
    equivariance(model)
    J = sp.Matrix(model.acceleration).jacobian(sp.Matrix(model.state))
    x0 = circle(sense)
    sub = dict(zip(model.state, x0))
    J = J.subs(sub, simultaneous=True).subs(V, R * Omega)
    return J.applyfunc(_reduce) if reduce else J


def _orbit(model: PlanarModel, sense: int):
    """{R: .., Omega: ..} of the closed-form orbit of this sense where there is exactly one (at the model's
    defaults), else {} (the steps keep the symbols R, Omega, and numbers come in at evaluation)."""
    from rayleigh_walker.theory.steps.circular import balance
    b = balance(model, sense)
    orbits = b.orbit_exprs() if b.closed_form else []
    if len(orbits) == 1:
        Rv, _, Wv = orbits[0]
        return {R: Rv, Omega: Wv}
    return {}


@lru_cache(maxsize=None)
def rows(model: PlanarModel, sense: int = 1):
    """(x-row, y-row) of the first-order system as Eq(autonomous part, periodic part), at the closed-form orbit
    where there is one (else in R, Omega), and A(t) in the state order (x_1, x_1', y_1, y_1')."""
    J = jacobian(model, sense)
    orb = _orbit(model, sense)
    J = J.applyfunc(lambda e: _reduce(e.subs(orb)))
    q = (x1(tau), y1(tau), x1(tau).diff(tau), y1(tau).diff(tau))
    out = []
    for i, f in enumerate((x1, y1)):
        lhs, rhs = f(tau).diff(tau, 2), sp.Integer(0)
        for j in range(4):
            mean, per = _split(J[i, j])
            lhs -= mean * q[j]
            rhs += per * q[j]
        coll = [x1(tau).diff(tau), y1(tau).diff(tau), x1(tau), y1(tau)]
        out.append(sp.Eq(sp.collect(sp.expand(lhs), coll, sp.factor), sp.collect(sp.expand(rhs), coll, sp.factor)))
    # A(t): rows x_1' = x_1', x_1'' = ..., y_1' = y_1', y_1'' = ...; J columns are (x, y, v_x, v_y)
    order = (0, 2, 1, 3)                                # (x, v_x, y, v_y) -> paper order
    A = sp.zeros(4, 4)
    A[0, 1] = A[2, 3] = 1
    for r, i in ((1, 0), (3, 1)):
        for c, j in enumerate(order):
            A[r, c] = sp.factor(J[i, j])
    return tuple(out), A, orb


def _trig_equal(a, b) -> bool:
    return is_zero(sp.expand_trig(sp.expand(a - b)))


@lru_cache(maxsize=None)
def derive(model: PlanarModel, sense: int = 1) -> dict[str, Derived]:
    """'linearized-x', 'linearized-y' (the paper's Eq. (5) for its model) and 'floquet-matrix' (Eq. (6))."""
    (rx, ry), A, orb = rows(model, sense)
    x0 = circle(sense)
    tr = Trace()
    tr.premise(f"model {model.name} with x = x_0 + eps x_1, y = y_0 + eps y_1 about the circle "
               f"(x_0, y_0) = ({sp.sstr(x0[0])}, {sp.sstr(x0[1])})" + (f", {sp.sstr(orb)}" if orb else ""),
               sp.Tuple(*x0[:2]))
    tr.record("linearise", "first order in eps: the Jacobian of a along the circle (d/d eps at eps = 0)",
              jacobian(model, sense))
    tr.record("collect", "each coefficient split into its mean over a period (left) and its periodic part (right), "
              "after product-to-sum (sin^2 = (1 - cos 2 Omega t)/2, ...)", sp.Tuple(rx, ry))
    forms = model.paper_forms or {}
    out = {}
    for lab, row in (("linearized-x", rx), ("linearized-y", ry)):
        cmp = None
        if lab in forms:
            pr = forms[lab]
            same = _trig_equal(row.lhs - row.rhs, pr.lhs - pr.rhs)
            cmp = Comparison(pr, same, "identical after expanding sin 2t, cos 2t" if same else
                             f"differs: derived minus printed = "
                             f"{sp.simplify(sp.expand_trig(row.lhs - row.rhs - pr.lhs + pr.rhs))}")
        out[lab] = Derived(lab, f"{model.name}: Eq. (5), the linearisation about the circle, {lab[-1]} row", row,
                           tuple(tr.steps), cmp, ("rotation-equivariance", "circular-orbit"))
    tr2 = Trace(list(tr.steps))
    tr2.record("identify", "A = d(Z_1')/dZ_1, Z_1 = (x_1, x_1', y_1, y_1')", A)
    period = sp.pi / orb.get(Omega, Omega)
    Jg = jacobian(model, sense)
    periodic = is_periodic(model, sense)
    tr2.record("check", f"A(t + pi/Omega) = A(t) for every R, Omega (here pi/Omega = {sp.sstr(period)}): {periodic}",
               Jg.subs(tau, tau + sp.pi / Omega) - Jg)
    if not periodic:
        raise RuntimeError(f"A(t) of {model.name} is not periodic with period {period}")
    cmp = None
    if "floquet-matrix" in forms:
        PA = forms["floquet-matrix"]
        same = all(_trig_equal(a, b) for a, b in zip(A, PA))
        cmp = Comparison(sp.Eq(sp.MatrixSymbol("A", 4, 4), PA, evaluate=False), same,
                         "entrywise identical" if same else
                         f"differs entrywise: {(A - PA).applyfunc(lambda e: sp.simplify(sp.expand_trig(e)))}")
    out["floquet-matrix"] = Derived("floquet-matrix", f"{model.name}: Eq. (6), A(t), period {sp.sstr(period)}",
                                    sp.Eq(sp.MatrixSymbol("A", 4, 4), A, evaluate=False), tuple(tr2.steps), cmp,
                                    ("linearized-x", "linearized-y"))
    return out


@lru_cache(maxsize=None)
def is_periodic(model: PlanarModel, sense: int = 1) -> bool:
    """A(t + pi/Omega) = A(t), shown in the orbit's own Omega (a symbol) for every R and Omega."""
    Jg = jacobian(model, sense)
    return all(_trig_equal(a, b) for a, b in zip(Jg.subs(tau, tau + sp.pi / Omega), Jg))


@lru_cache(maxsize=None)
def trace_integral(model: PlanarModel, sense: int = 1):
    """int_0^{pi/Omega} tr A dt (Liouville: det U = exp of this), at the closed-form orbit."""
    _, A, orb = rows(model, sense)
    return sp.simplify(sp.integrate(A.trace(), (tau, 0, sp.pi / orb.get(Omega, Omega))))


def trace_recipe(model: PlanarModel) -> dict:
    """parameters -> int_0^{pi/Omega} tr A dt (trace_integral), math back end, for theory.compiled."""
    return {"functions": [(model.symbols, trace_integral(model), "math", False)]}


def inertial_recipe(model: PlanarModel, sense: int = 1) -> dict:
    """(t, R, Omega, *parameters) -> the 8 entries of rows 2 and 4 of A(t), state (x_1, x_1', y_1, y_1'), numpy
    with scipy's special functions (machinery.evaluate.matrix_4x4 assembles A(t) from them)."""
    J = jacobian(model, sense, reduce=False)
    entries = [J[i, j] for i in (0, 1) for j in (0, 2, 1, 3)]
    return {"functions": [((tau, R, Omega) + model.symbols, entries, ["numpy", "scipy"], True)]}


@lru_cache(maxsize=None)
def lambdified_matrix(model: PlanarModel, sense: int = 1):
    """A(t, R, Omega, *parameters) -> array (..., 4, 4), generated here (inertial_recipe; theory.compiled gives
    the same through the cache); broadcasts over t."""
    ((args, exprs, modules, cse),) = inertial_recipe(model, sense)["functions"]
    return matrix_4x4(sp.lambdify(args, exprs, modules=modules, cse=cse))
