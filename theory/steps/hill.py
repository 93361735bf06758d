"""Pipeline step 5: the Floquet exponents by harmonic balance of the inertial linearisation (Sec. III D).

1. Basis. With u = x_1 + i y_1 and v = x_1 - i y_1 the rows of `linearize` become a u-row and a v-row
   whose periodic coefficients are e^{+-2 i Omega t}: rotation equivariance leaves only these.
2. Ansatz. u = U e^{mu t} e^{2 i s Omega t}, v = W e^{mu t} for the orbit of sense s. For the paper's
   model (s = 1, Omega = 1) this is its ansatz x_1 = -i e^{mu t}(1 - a e^{2it}), y_1 = e^{mu t}(1 + a e^{2it})
   with U = 2 i a, W = -2 i. SymPy substitutes, divides by the exponentials and checks that nothing
   depends on t any more: the harmonic series closes exactly at the first harmonic (the paper's "...").
3. The 2x2 system in (U, W) has a solution when its determinant vanishes: a quartic in mu. With
   mu = lambda - i s Omega it is (a constant times) the co-rotating characteristic polynomial (step 4),
   which this step checks; mu is defined modulo 2 i Omega (the period of A(t) is pi/Omega).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Comparison, Derived, Trace, is_zero
from rayleigh_walker.theory.steps.linearize import rows
from rayleigh_walker.theory.models.planar import PlanarModel

tau, mu, lam, Omega = S.tau, S.mu, S.lam, S.Omega
U, W = sp.symbols("U W")
u_f, v_f = sp.Function("u"), sp.Function("v")


def _uv_rows(model: PlanarModel, sense: int):
    (rx, ry), _, orb = rows(model, sense)
    res = [r.lhs - r.rhs for r in (rx, ry)]
    sub = {S.x1(tau): (u_f(tau) + v_f(tau)) / 2, S.y1(tau): (u_f(tau) - v_f(tau)) / (2 * sp.I)}
    ru = sp.expand((res[0] + sp.I * res[1]).subs(sub).doit())
    rv = sp.expand((res[0] - sp.I * res[1]).subs(sub).doit())
    return ru, rv, orb


@lru_cache(maxsize=None)
def harmonic_balance(model: PlanarModel, sense: int = 1):
    """(trace, polynomial in mu, frequency Omega of the orbit): the determinant of the first-harmonic block."""
    ru, rv, orb = _uv_rows(model, sense)
    W_orb = orb.get(Omega, Omega)
    tr = Trace()
    tr.premise("u = x_1 + i y_1, v = x_1 - i y_1 in the rows of Eq. (5); ansatz u = U e^{mu t} e^{2 i s Omega t}, "
               "v = W e^{mu t} (for the paper's model: x_1 = -i e^{mu t}(1 - a e^{2it}), y_1 = e^{mu t}(1 + a e^{2it}), "
               "U = 2 i a, W = -2 i)", sp.Tuple(ru, rv))
    ans = {u_f(tau): U * sp.exp((mu + 2 * sp.I * sense * W_orb) * tau), v_f(tau): W * sp.exp(mu * tau)}

    def balance(e, shift):
        e = e.subs(ans).doit().rewrite(sp.exp)
        e = sp.expand(sp.powsimp(sp.expand(e * sp.exp(-(mu + shift) * tau)), combine="exp"))
        return sp.expand(sp.simplify(e))

    bu = tr.apply("substitute", "u-row divided by e^{mu t} e^{2 i s Omega t}",
                  lambda _: balance(ru, 2 * sp.I * sense * W_orb), None)
    bv = tr.apply("substitute", "v-row divided by e^{mu t}", lambda _: balance(rv, 0), None)
    closed = not (bu.has(tau) or bv.has(tau))
    tr.record("project", f"no harmonic other than the ansatz's is left (the series closes at the first harmonic): "
              f"{closed}", sp.Tuple(bu, bv))
    if not closed:
        raise RuntimeError(f"the first-harmonic ansatz does not close for {model.name}: {bu}, {bv}")
    M = sp.Matrix([[bu.coeff(U), bu.coeff(W)], [bv.coeff(U), bv.coeff(W)]]).applyfunc(sp.expand)
    if not all(is_zero(e) for e in (sp.Matrix([bu, bv]) - M * sp.Matrix([U, W]))):
        raise RuntimeError("the balances are not linear in (U, W)")
    det = tr.apply("solve", "(U, W) != 0 needs det = 0: a polynomial in mu", lambda m: sp.expand(m.det()), M)
    return tr, sp.Poly(det, mu).monic(), W_orb


@lru_cache(maxsize=None)
def derive(model: PlanarModel, sense: int = 1) -> dict[str, Derived]:
    """'characteristic-polynomial': the harmonic-balance polynomial, shifted mu = lambda - i s Omega, compared
    with the co-rotating one."""
    from rayleigh_walker.theory.steps.corotating import characteristic
    tr, P_mu, W_orb = harmonic_balance(model, sense)
    tr = Trace(list(tr.steps))
    tr.record("identify", "monic polynomial in mu", P_mu.as_expr())
    shifted = tr.apply("substitute", "mu = lambda - i s Omega (mu is defined modulo 2 i Omega: mu = lambda + i "
                       "s Omega too)", lambda p: sp.expand(p.as_expr().subs(mu, lam - sp.I * sense * W_orb)), P_mu)
    if shifted.has(sp.I):
        raise RuntimeError(f"shifted polynomial has complex coefficients: {shifted}")
    eq = sp.Eq(sp.collect(shifted, lam), 0)
    corot = sp.Poly(characteristic(model, sense), lam).monic().as_expr()
    same = is_zero(corot - shifted)
    cmp = Comparison(sp.Eq(sp.Symbol("P"), corot), same,
                     "equals the characteristic polynomial of the co-rotating linearisation" if same else
                     f"differs from the co-rotating polynomial {sp.sstr(corot)}")
    tr.record("compare", f"the co-rotating characteristic polynomial (made monic) is the same: {same}", corot)
    if not same:
        raise RuntimeError(f"harmonic balance and co-rotating frame disagree for {model.name}: {cmp.detail}")
    d = Derived("characteristic-polynomial", f"{model.name}: Sec. III D, harmonic balance of Eq. (5); "
                "lambda = mu + i s Omega (mod 2 i Omega)", eq, tuple(tr.steps), None, ("linearized-x", "linearized-y"))
    return {d.label: d}
