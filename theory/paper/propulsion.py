"""The appendix: the one-bounce wave force, its expansion to the Rayleigh form, gamma_0 and V_0.

Premise: h(X) = h_0 J_0(k_F |X - r(t - T_F)|) with r(t - T_F) = r(t) - V T_F, and
F_wave = -C grad_X h evaluated at the drop X = r(t). The gradient is computed by SymPy; the
force comes out along V/|V| with magnitude C h_0 k_F J_1(k_F V T_F). The paper prints
C h_0 J_1(k_F V T_F): the chain-rule factor k_F is missing, which also makes the printed force
dimensionally inconsistent with F = -C grad h. The paper's gamma_0 and V_0 follow from the
derived ones by the replacement C k_F -> C.

Beyond the paper: the exact free-walking speed of the untruncated force (mpmath), and the
relative error of the truncated V_0 as a function of z = k_F V T_F.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Comparison, Derived, Trace, compare, is_zero
from rayleigh_walker.theory.machinery.dimensions import is_consistent


theta = sp.Symbol("theta", real=True)                 # direction of V
X1, X2 = sp.symbols("X_1 X_2", real=True)            # field point
r1, r2 = sp.symbols("r_1 r_2", real=True)            # drop position r(t)


def wave_field():
    """h at field point X, one bounce at r(t - T_F) = r - V T_F, V = V (cos theta, sin theta)."""
    p1 = r1 - S.V * sp.cos(theta) * S.T_F
    p2 = r2 - S.V * sp.sin(theta) * S.T_F
    return S.h_0 * sp.besselj(0, S.k_F * sp.sqrt((X1 - p1) ** 2 + (X2 - p2) ** 2))


def _gradient(hx):
    return sp.Matrix([hx.diff(X1), hx.diff(X2)])


def _at_drop(g):
    return g.subs({X1: r1, X2: r2}).applyfunc(lambda e: sp.simplify(sp.trigsimp(e)))


def _project(F):
    """Tangential (along V/|V|) and normal components of a force vector."""
    e_t = sp.Matrix([sp.cos(theta), sp.sin(theta)])
    e_n = sp.Matrix([-sp.sin(theta), sp.cos(theta)])
    return sp.Matrix([sp.simplify(F.dot(e_t)), sp.simplify(F.dot(e_n))])


def _dim_note(eq) -> str:
    ok, why = is_consistent(eq)
    return ("dimensions consistent: " if ok else "DIMENSIONALLY INCONSISTENT: ") + why


PAPER_WAVE_FORCE = sp.Eq(S.F_wave, S.C * S.h_0 * sp.besselj(1, S.k_F * S.V * S.T_F))
PAPER_WAVE_SERIES = sp.Eq(S.F_wave, S.C * S.h_0 / 2 * (S.k_F * S.V * S.T_F - (S.k_F * S.V * S.T_F) ** 3 / 8))
PAPER_GAMMA0 = sp.Eq(S.gamma_0, S.k_F * S.T_F * S.C * S.h_0 / 2 - S.mu_0)
PAPER_V0 = sp.Eq(S.V_0, sp.sqrt(16 * S.gamma_0 / (S.C * S.h_0 * (S.k_F * S.T_F) ** 3)))


def _paper_compare(derived_eq: sp.Eq, paper_eq: sp.Eq) -> Comparison:
    """Compare with the printed form; if they differ, test whether C k_F -> C maps one onto the other."""
    base = compare(derived_eq, paper_eq)
    if base.agrees:
        return Comparison(paper_eq, True, base.detail + "; " + _dim_note(paper_eq))
    mapped = derived_eq.subs(S.C, S.C / S.k_F)
    relation = ""
    if is_zero((mapped.rhs - mapped.lhs) - (paper_eq.rhs - paper_eq.lhs)):
        relation = "C k_F -> C"
        how = "the printed form equals the derived one with C k_F replaced by C (the k_F of grad J_0 is dropped)"
    else:
        how = base.detail
    return Comparison(paper_eq, False, f"{how}; printed form: {_dim_note(paper_eq)}; "
                                       f"derived form: {_dim_note(derived_eq)}", relation)


@lru_cache(maxsize=None)
def derive() -> dict[str, Derived]:
    tr = Trace()
    hx = tr.premise("one-bounce wave field h = h_0 J_0(k_F |X - r(t - T_F)|), r(t - T_F) = r(t) - V T_F, "
                    "V = V (cos theta, sin theta)", wave_field())
    g = tr.apply("differentiate", "grad_X h (SymPy diff of the Bessel field)", _gradient, hx)
    g0 = tr.apply("substitute", "evaluate at the drop, X = r(t)", _at_drop, g)
    F = tr.apply("substitute", "F_wave = -C grad h", lambda e: -S.C * e, g0)
    Ftn = tr.apply("project", "components along V/|V| (tangential) and normal to it", _project, F)
    if not is_zero(Ftn[1]):
        raise RuntimeError(f"one-bounce force has a normal component {Ftn[1]}")
    wave_eq = sp.Eq(S.F_wave, Ftn[0])
    tr.record("identify", "normal component vanishes: F_wave = F_wave(V) V/|V| with", wave_eq)
    tr.record("check", _dim_note(wave_eq), wave_eq)
    wave = Derived("wave-force", "Appendix, F_wave = C h_0 J_1(k_F V T_F) V/|V|", wave_eq,
                   tuple(tr.steps), _paper_compare(wave_eq, PAPER_WAVE_FORCE))

    tr2 = Trace(list(tr.steps))
    ser = tr2.apply("series", "expand J_1 in V to cubic order (series to order 4)",
                    lambda e: sp.series(e, S.V, 0, 4).removeO(), Ftn[0])
    series_eq = sp.Eq(S.F_wave, sp.expand(ser))
    series = Derived("wave-force-cubic", "Appendix, cubic expansion of F_wave", series_eq,
                     tuple(tr2.steps), _paper_compare(series_eq, PAPER_WAVE_SERIES), ("wave-force",))
    Fp = tr2.apply("substitute", "F_p = -mu_0 V + F_wave", lambda e: sp.expand(-S.mu_0 * S.V + e), ser)
    c1, c3 = sp.Poly(Fp, S.V).coeff_monomial(S.V), sp.Poly(Fp, S.V).coeff_monomial(S.V**3)
    tr2.record("collect", "collect powers of V: coefficients of V and V^3", sp.Tuple(c1, c3))
    target = S.gamma_0 * S.V * (1 - S.V**2 / S.V_0**2)
    sol = sp.solve([sp.Eq(c1, S.gamma_0), sp.Eq(c3, -S.gamma_0 / S.V_0**2)], [S.gamma_0, S.V_0], dict=True)
    sol = [s for s in sol if s[S.V_0].subs(S.gamma_0, 1).is_positive is not False]
    if len(sol) != 1:
        raise RuntimeError(f"could not identify gamma_0, V_0 uniquely: {sol}")
    (sol,) = sol
    tr2.record("identify", "match with gamma_0 V (1 - V^2/V_0^2): solve for gamma_0 and V_0",
               sp.Tuple(sp.Eq(S.gamma_0, sol[S.gamma_0]), sp.Eq(S.V_0, sol[S.V_0])))
    prop_eq = sp.Eq(S.F_p, target)
    if not is_zero(target.subs(S.V_0, sol[S.V_0]).subs(S.gamma_0, sol[S.gamma_0]) - Fp):
        raise RuntimeError("identified Rayleigh form does not reproduce the expanded force")
    # the comparison: the expanded force (base parameters) against the printed Rayleigh form at the
    # identified gamma_0, V_0
    printed_at_sol = sp.Eq(S.F_p, target.subs(S.V_0, sol[S.V_0]).subs(S.gamma_0, sol[S.gamma_0]))
    prop = Derived("propulsion-force", "Appendix and Eq. (1), F_p = gamma_0 V (1 - V^2/V_0^2)", prop_eq,
                   tuple(tr2.steps), compare(sp.Eq(S.F_p, Fp), printed_at_sol,
                                             "-mu_0 V + cubic F_wave equals the printed Rayleigh form with "
                                             "the identified gamma_0 and V_0"),
                   ("wave-force",))
    g0_eq = sp.Eq(S.gamma_0, sol[S.gamma_0])
    gamma0 = Derived("gamma0", "Appendix, gamma_0 = k_F T_F C h_0/2 - mu_0", g0_eq, tuple(tr2.steps),
                     _paper_compare(g0_eq, PAPER_GAMMA0), ("propulsion-force",))
    # V_0 written with gamma_0 kept as a symbol, as the paper prints it
    v0_expr = sp.sqrt(sp.factor(-S.gamma_0 / c3))
    v0_eq = sp.Eq(S.V_0, v0_expr)
    free = Derived("free-speed", "Appendix, V_0 = (16 gamma_0/(C h_0 (k_F T_F)^3))^(1/2)", v0_eq,
                   tuple(tr2.steps), _paper_compare(v0_eq, PAPER_V0), ("propulsion-force", "gamma0"))
    # beyond the paper: the untruncated balance
    tr3 = Trace(list(tr.steps))
    exact_eq = sp.Eq(S.mu_0 * S.V, Ftn[0])
    tr3.record("identify", "free walking: F_p = 0 with the untruncated force, -mu_0 V + F_wave(V) = 0", exact_eq)
    exact = Derived("free-speed-exact", "beyond the paper: free speed of the untruncated force", exact_eq,
                    tuple(tr3.steps), None, ("wave-force",))
    return {d.label: d for d in (wave, series, prop, gamma0, free, exact)}


@lru_cache(maxsize=None)
def truncation_error():
    """Relative error V_0(truncated)/V(exact) - 1 as a function of z = k_F V T_F at the exact speed.

    Derived by eliminating mu_0 with the exact balance mu_0 = C h_0 k_F J_1(z)/V. Returns
    (expression in z, its series to O(z^6)).
    """
    d = derive()
    mu0_exact = sp.solve(d["free-speed-exact"].equation, S.mu_0)[0]
    v0 = d["free-speed"].rhs.subs(S.gamma_0, d["gamma0"].rhs).subs(S.mu_0, mu0_exact)
    err = sp.simplify((v0 / S.V).subs(S.V, S.z / (S.k_F * S.T_F))) - 1
    if err.has(S.C, S.h_0, S.k_F, S.T_F):
        raise RuntimeError(f"truncation error does not reduce to a function of z: {err}")
    return err, sp.series(err, S.z, 0, 6).removeO()


# --- generated code: the recipes (theory.paper_code runs them through the cache) ---------------------------

def gamma0_recipe() -> dict:
    """(Ch_0, k_F, T_F, mu_0) -> gamma_0 = Ch_0 k_F^2 T_F/2 - mu_0 (the derived form, with C h_0 = Ch_0), math."""
    Ch_0 = sp.Symbol("Ch_0", positive=True)
    g0 = derive()["gamma0"].rhs.subs(S.C, Ch_0 / S.h_0)
    return {"functions": [((Ch_0, S.k_F, S.T_F, S.mu_0), g0, "math", False)]}


def free_speed_recipe() -> dict:
    """(V, C, h_0, k_F, T_F, mu_0) -> mu_0 V - C h_0 k_F J_1(k_F T_F V) (mpmath), the untruncated balance;
    (C, h_0, k_F, T_F, mu_0) -> V_0 of the cubic truncation (math)."""
    d = derive()
    exact = d["free-speed-exact"].rhs - d["free-speed-exact"].lhs
    v0 = d["free-speed"].rhs.subs(S.gamma_0, d["gamma0"].rhs)
    args = (S.C, S.h_0, S.k_F, S.T_F, S.mu_0)
    return {"functions": [((S.V,) + args, exact, "mpmath", False), (args, v0, "math", False)]}
