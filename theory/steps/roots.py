"""Pipeline step 6: the characteristic polynomial's roots, their labels and the Floquet exponents.

1. Rotation. P(lambda) has the factor lambda exactly when P(0) = 0; its mode is the rotation, because
   (0, R, 0, 0) is a null vector of the co-rotating matrix (step 4). P = lambda Q.
2. Labels, from the roots themselves. For a cubic Q in one parameter p: its discriminant term
   q^2/4 + p^3/27 keeps one sign for p > 0 (Sturm count) and then Q has one real root and a complex pair
   for every p > 0 ('real', 'pair+' with Im > 0, 'pair-'); Cardano gives them in closed form. The model
   may name the labels as its paper does (`mode_names`: the paper's fast, neutral, slow+, slow-).
3. Floquet exponents. The inertial A(t) has period pi/Omega; a root lambda of the co-rotating frame is the
   multiplier rho = -exp(lambda pi/Omega) (the frame turns by pi in one period), so
   mu = log(rho)/pi = lambda/Omega + i, in units of the orbital frequency, Im mu wrapped into (-1, 1]
   (the wrap is found at one parameter value and checked across six decades). The rotation gives
   mu = i and the multiplier -1, both computed here, not typed.
4. For the paper's model, asymptotic series of each root as p -> oo and p -> 0 (dominant balance, then
   order by order), Routh-Hurwitz on Q, and the maximiser of the slowest decay rate (Vieta).
"""
from __future__ import annotations

import math
from functools import lru_cache

import mpmath
import numpy as np
import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.steps.corotating import characteristic, rotation_is_null
from rayleigh_walker.theory.machinery.derived import Comparison, Derived, Trace, is_zero
from rayleigh_walker.theory.machinery.evaluate import named_values
from rayleigh_walker.theory.models.planar import ModelError, PlanarModel

lam, mu = S.lam, S.mu
GENERIC = ("real", "rotation", "pair+", "pair-")


def parameter_of(model: PlanarModel, parameter=None) -> sp.Symbol:
    """The parameter of a one-parameter analysis: the given one, or the model's only parameter."""
    if parameter is not None:
        return parameter
    if len(model.symbols) != 1:
        raise ModelError(f"model {model.name!r} has parameters {', '.join(map(str, model.symbols))}: name the one "
                         "to vary")
    return model.symbols[0]


def names(model: PlanarModel) -> dict:
    """generic label -> the model's name for it (its paper's names where it has them)."""
    return {g: model.mode_names.get(g, g) for g in GENERIC}


@lru_cache(maxsize=None)
def factored(model: PlanarModel, sense: int = 1) -> sp.Poly:
    """Q(lambda) = P(lambda)/lambda: the characteristic polynomial without the rotation root."""
    if model.has_delay:
        raise ModelError(f"model {model.name!r} has a delay: its characteristic function is not a polynomial")
    P = sp.Poly(characteristic(model, sense), lam)
    if not is_zero(P.eval(0)):
        raise RuntimeError(f"lambda = 0 is not a root of the characteristic polynomial of {model.name}")
    if not rotation_is_null(model, sense):
        raise RuntimeError(f"the zero root of {model.name} is not the rotation")
    q, r = sp.div(P, sp.Poly(lam, lam))
    if not r.is_zero:
        raise RuntimeError("lambda does not divide P")
    return sp.Poly(q.monic(), lam)


@lru_cache(maxsize=None)
def cardano(model: PlanarModel, sense: int = 1):
    """Closed-form roots of a cubic Q with one real root and a complex pair for every parameter value > 0."""
    Q = factored(model, sense)
    if Q.degree() != 3:
        raise ModelError(f"Q of {model.name} has degree {Q.degree()}: Cardano needs a cubic")
    a2, a1, a0 = [Q.coeff_monomial(lam**k) for k in (2, 1, 0)]
    p = sp.expand(a1 - a2**2 / 3)
    q = sp.expand(2 * a2**3 / 27 - a2 * a1 / 3 + a0)
    D = sp.expand(q**2 / 4 + p**3 / 27)
    A = (q / 2 + sp.sqrt(D)) ** sp.Rational(1, 3)
    shift = -a2 / 3
    u, v = p / (3 * A), -A
    return {"p": p, "q": q, "D": D, "A": A, "real": shift + u + v,
            "pair+": shift - (u + v) / 2 + sp.I * sp.sqrt(3) / 2 * (u - v),
            "pair-": shift - (u + v) / 2 - sp.I * sp.sqrt(3) / 2 * (u - v)}


@lru_cache(maxsize=None)
def one_real_and_a_pair(model: PlanarModel, sense: int = 1) -> bool:
    """q^2/4 + p^3/27 > 0 for every parameter value > 0 (Sturm count of its numerator and one sample)."""
    par = parameter_of(model)
    D = sp.factor(cardano(model, sense)["D"])
    num, den = sp.fraction(sp.together(D))
    no_root = all(sp.Poly(f, par).count_roots(0, None) == 0 for f in (num, den) if f.has(par))
    return bool(no_root and D.subs(par, 1) > 0)


def _wrap(expr, par, points=(1, sp.Rational(1, 1000), 1000)):
    """expr - 2 i n with n such that Im lies in (-1, 1] at every parameter value of `points` (the same n)."""
    n = None
    for g in points:
        im = float(sp.im(sp.N(expr.subs(par, g), 30)))
        k = math.ceil((im - 1) / 2)            # Im - 2k in (-1, 1]
        if n is None:
            n = k
        elif k != n:
            raise RuntimeError(f"the wrap of {expr} changes between parameter values")
    return sp.expand(expr - 2 * sp.I * n)


@lru_cache(maxsize=None)
def exponents(model: PlanarModel, sense: int = 1) -> dict:
    """{the model's mode name: mu(parameter)}: mu = lambda/Omega + i with Im in (-1, 1], from Cardano."""
    from rayleigh_walker.theory.steps.linearize import _orbit
    if not one_real_and_a_pair(model, sense):
        raise RuntimeError(f"Q of {model.name} does not keep one real root and a pair for all parameter values")
    par = parameter_of(model)
    Wv = _orbit(model, sense).get(S.Omega, S.Omega)
    c = cardano(model, sense)
    lams = {"real": c["real"], "rotation": sp.Integer(0), "pair+": c["pair+"], "pair-": c["pair-"]}
    nm = names(model)
    return {nm[g]: _wrap(sp.expand(l / Wv) + sp.I, par) for g, l in lams.items()}


def multiplier(mu_value):
    """rho = exp(pi mu) (the monodromy over pi/Omega)."""
    return sp.exp(sp.pi * mu_value)


@lru_cache(maxsize=None)
def rotation_mode(model: PlanarModel, sense: int = 1):
    """The rotation's mode in the inertial frame, d/dpsi of the circle, and its multiplier (derived).

    Returns {mode: (x_1, y_1), solves: it solves the rows of Eq. (5), multiplier: exp(pi mu_rotation)}."""
    from rayleigh_walker.theory.steps.linearize import circle, rows
    psi = sp.Symbol("psi")
    (rx, ry), _, orb = rows(model, sense)
    tau = S.tau
    x0, y0, _, _ = circle(sense)
    shifted = [e.subs(tau, tau + psi / orb.get(S.Omega, S.Omega)).subs(orb) for e in (x0, y0)]
    mode = [sp.diff(e, psi).subs(psi, 0) for e in shifted]
    res = [sp.simplify(sp.expand_trig((r.lhs - r.rhs).subs({S.x1(tau): mode[0], S.y1(tau): mode[1]}).doit()))
           for r in (rx, ry)]
    mu0 = exponents(model, sense)[names(model)["rotation"]]
    return {"mode": tuple(mode), "solves": all(r == 0 for r in res), "mu": mu0,
            "multiplier": sp.simplify(multiplier(mu0))}


# --- asymptotics, stability, the fastest convergence ---------------------------------------------------

def asymptotic_root(poly, par, c0, scale: int, small: str, n_terms: int = 3, max_order: int = 12):
    """Regular perturbation series of a root of poly(lambda, par).

    small = 'large' (par -> oo, eps = 1/par) or 'small' (par -> 0, eps = par);
    lambda = eps^(-scale) (c0 + c1 eps + c2 eps^2 + ...). Coefficients are solved order by order
    from the Laurent polynomial in eps (exact, no truncation error); stops after n_terms non-zero
    terms. Raises if an order cannot be balanced.
    """
    ep = sp.Symbol("varepsilon", positive=True)
    Gsub = 1 / ep if small == "large" else ep
    cs = [sp.sympify(c0)]
    c = sp.Symbol("c")
    for k in range(1, max_order):
        trial = ep ** (-scale) * (sum(cj * ep**j for j, cj in enumerate(cs)) + c * ep**k)
        e = sp.expand(poly.subs(par, Gsub).subs(lam, trial) * ep ** (4 * max_order))
        P = sp.Poly(e, ep)
        sol = None
        for (deg,), coeff in sorted(P.terms(), key=lambda t: t[0][0]):
            coeff = sp.expand(coeff)
            if coeff == 0:
                continue
            if not coeff.has(c):
                raise RuntimeError(f"order eps^{deg}: unbalanced term {coeff} (wrong scaling?)")
            s = sp.solve(coeff, c)
            if len(s) != 1:
                raise RuntimeError(f"order eps^{deg}: cannot solve {coeff} = 0 for the next coefficient")
            sol = sp.simplify(s[0])
            break
        cs.append(sol)
        terms = [(j, cj) for j, cj in enumerate(cs) if cj != 0]
        if len(terms) >= n_terms:
            break
    gam = par if small == "large" else 1 / par
    return sp.Add(*[cj * gam ** (scale - j) for j, cj in enumerate(cs) if cj != 0])


def dominant_balance(poly, par, scale: int, small: str):
    """Non-zero leading coefficients c0 of roots lambda = eps^(-scale) (c0 + ...) of poly(lambda, par)."""
    ep = sp.Symbol("varepsilon", positive=True)
    c = sp.Symbol("c")
    e = sp.expand(poly.subs(par, 1 / ep if small == "large" else ep).subs(lam, c * ep ** (-scale)) * ep**20)
    P = sp.Poly(e, ep)
    (deg,), lead = min(P.terms(), key=lambda t: t[0][0])
    return [r for r in sp.solve(sp.expand(lead), c) if r != 0]


def _pick(roots, kind):
    """The real root ('real'), or the one with positive / negative imaginary part ('+', '-')."""
    if kind == "real":
        (r,) = [r for r in roots if r.is_real]
    else:
        (r,) = [r for r in roots if (sp.im(r) > 0) == (kind == "+") and sp.im(r) != 0]
    return r


@lru_cache(maxsize=None)
def asymptotics(model: PlanarModel, n_terms: int = 3, sense: int = 1):
    """Series of the three roots of Q for parameter -> oo ('large') and -> 0 ('small'), by the model's names.

    The leading balances come from `dominant_balance`: a root scaling like the parameter (or its inverse)
    and a pair of order one."""
    par = parameter_of(model)
    Q = factored(model, sense).as_expr()
    nm = names(model)
    out = {}
    for regime, fast_scale in (("large", 1), ("small", -1)):
        fast0 = _pick(dominant_balance(Q, par, fast_scale, regime), "real")
        pair0 = dominant_balance(Q, par, 0, regime)
        out[regime] = {nm["real"]: asymptotic_root(Q, par, fast0, fast_scale, regime, n_terms),
                       nm["pair+"]: asymptotic_root(Q, par, _pick(pair0, "+"), 0, regime, n_terms),
                       nm["pair-"]: asymptotic_root(Q, par, _pick(pair0, "-"), 0, regime, n_terms)}
    return out


@lru_cache(maxsize=None)
def routh_hurwitz(model: PlanarModel, sense: int = 1):
    """Routh-Hurwitz conditions for a cubic Q (all roots Re < 0), and whether they hold for every parameter > 0."""
    par = parameter_of(model)
    Q = factored(model, sense)
    a2, a1, a0 = [Q.coeff_monomial(lam**k) for k in (2, 1, 0)]
    conds = {"a2 > 0": a2, "a1 > 0": a1, "a0 > 0": a0, "a2 a1 - a0 > 0": sp.expand(a2 * a1 - a0)}
    holds = all(sp.ask(sp.Q.positive(e), sp.Q.positive(par)) for e in conds.values())
    return conds, bool(holds)


@lru_cache(maxsize=None)
def convergence_rate(model: PlanarModel, sense: int = 1):
    """Slowest non-rotation decay rate b(parameter) and its maximiser, in closed form (Vieta).

    Q = (lambda + a)((lambda + b)^2 + w^2): matching coefficients gives b and the parameter as functions
    of the real root's rate a; maximising b over a gives a_m, b_max and the parameter there."""
    par = parameter_of(model)
    a, b, w2 = sp.symbols("a b w2", positive=True)
    Q = factored(model, sense)
    prod = sp.Poly(sp.expand((lam + a) * ((lam + b) ** 2 + w2)), lam)
    eqs = [sp.Eq(prod.coeff_monomial(lam**k), Q.coeff_monomial(lam**k)) for k in (2, 1, 0)]
    sol = sp.solve(eqs, [b, par, w2], dict=True)
    sol = [s for s in sol if all(v.subs(a, sp.Rational(3, 2)).is_positive for v in s.values())]
    if len(sol) != 1:
        raise RuntimeError(f"Vieta parametrisation not unique: {sol}")
    (sol,) = sol
    crit = [r for r in sp.solve(sp.diff(sol[b], a), a) if r.is_positive]
    (a_m,) = crit
    b_m = sp.simplify(sol[b].subs(a, a_m))
    p_m = sp.simplify(sol[par].subs(a, a_m))
    second = sp.simplify(sp.diff(sol[b], a, 2).subs(a, a_m))
    fast_slower = sp.simplify(a - sol[b])   # > 0: the real root always decays faster than the pair
    return {"b_of_a": sol[b], "parameter_of_a": sol[par], "w2_of_a": sol[w2], "a_m": a_m, "b_max": b_m,
            "parameter_m": p_m, "is_max": bool(second.is_negative), "a_minus_b": sp.factor(fast_slower)}


def _check_roots(model, roots, samples=(sp.Rational(1, 1000), sp.Rational(1, 3), 1, 7, 1000)):
    par = parameter_of(model)
    Q = factored(model).as_expr()
    worst = 0
    for g in samples:
        for r in roots:
            root = sp.N(r.subs(par, g), 50)                  # evaluate the closed form first, then Q
            val = sp.N(Q.subs({lam: root, par: g}), 50)
            worst = max(worst, abs(complex(val)) / max(1.0, float(g)) ** 3)
    return worst


@lru_cache(maxsize=None)
def derive(model: PlanarModel) -> dict[str, Derived]:
    """'floquet-exponents' (Cardano, labels from the roots), 'floquet-asymptotic' and 'gamma-m-linear' where
    the model carries the paper's printed forms of them."""
    from rayleigh_walker.theory.steps.hill import derive as derive_hill
    poly = derive_hill(model)["characteristic-polynomial"]
    par = parameter_of(model)
    nm = names(model)
    tr = Trace(list(poly.steps))
    Q = factored(model)
    tr.record("collect", f"P(lambda) = lambda Q(lambda); lambda = 0 is the rotation (null vector (0, R, 0, 0) of the "
              f"co-rotating matrix): the mode '{nm['rotation']}'", Q.as_expr())
    c = cardano(model)
    tr.record("substitute", "depressed cubic lambda = s - a2/3: s^3 + p s + q = 0", sp.Tuple(c["p"], c["q"]))
    if not one_real_and_a_pair(model):
        raise RuntimeError(f"q^2/4 + p^3/27 changes sign for {par} > 0: Cardano branch not uniform")
    tr.record("check", f"q^2/4 + p^3/27 has no root for {par} > 0 (Sturm count) and is positive at {par} = 1: one real "
              f"root ('{nm['real']}') and a complex pair ('{nm['pair+']}' with Im > 0, '{nm['pair-']}') for every "
              f"{par} > 0", sp.factor(c["D"]))
    tr.record("solve", "Cardano with the real cube root A = (q/2 + sqrt(q^2/4 + p^3/27))^(1/3)",
              sp.Tuple(c["real"], c["pair+"], c["pair-"]))
    worst = _check_roots(model, [c["real"], c["pair+"], c["pair-"]])
    tr.record("check", f"|Q(root)| at {par} = 1/1000, 1/3, 1, 7, 1000 (50 digits): {worst:.1e}", sp.Float(worst, 3))
    if worst > 1e-30:
        raise RuntimeError(f"Cardano roots do not solve Q: residual {worst}")
    ex = exponents(model)
    rot = rotation_mode(model)
    tr.record("identify", f"mu = lambda/Omega + i, Im mu in (-1, 1]; the rotation: mu = {sp.sstr(rot['mu'])}, "
              f"multiplier exp(pi mu) = {sp.sstr(rot['multiplier'])}", sp.Tuple(rot["mu"], rot["multiplier"]))
    order = [nm[g] for g in GENERIC]
    out = {}
    out["floquet-exponents"] = Derived(
        "floquet-exponents", f"{model.name}: Sec. III D and Fig. 6(c,d): mu for modes ({', '.join(order)})",
        sp.Eq(sp.MatrixSymbol("mu", 4, 1), sp.Matrix([ex[m] for m in order]), evaluate=False), tuple(tr.steps),
        None, ("characteristic-polynomial",))
    forms = model.paper_forms or {}
    if "floquet-asymptotic" in forms:
        out["floquet-asymptotic"] = _asymptotic_derived(model, poly, forms["floquet-asymptotic"], order)
    if "gamma-m-linear" in forms:
        out["gamma-m-linear"] = _rate_derived(model, poly, forms["gamma-m-linear"])
    return out


def _asymptotic_derived(model, poly, printed, order) -> Derived:
    par = parameter_of(model)
    asym = asymptotics(model)
    nm = names(model)
    tr = Trace(list(poly.steps))
    for regime in ("large", "small"):
        for m in (nm["real"], nm["pair+"], nm["pair-"]):
            tr.record("series", f"{par} -> {'oo' if regime == 'large' else '0'}, {m}: lambda =", asym[regime][m])
    big = {m: _wrap(asym["large"][m] + sp.I, par, points=(100, 1000, 10**4)) for m in asym["large"]}   # its regime
    big[nm["rotation"]] = exponents(model)[nm["rotation"]]
    large_mu = sp.Matrix([big[m] for m in order])
    agrees = all(sp.simplify(sp.limit(large_mu[i] - printed[i], par, sp.oo)) == 0 for i in range(4))
    corr = "; ".join(f"{m} {sp.sstr(sp.expand(large_mu[i] - printed[i]))}" for i, m in enumerate(order)
                     if sp.expand(large_mu[i] - printed[i]) != 0)
    return Derived("floquet-asymptotic", f"{model.name}: Sec. III D: 2 pi f_s = 1 + 2 Gamma i, f_0, f_1 = 1 +- sqrt 2; "
                   "Fig. 6 caption", sp.Eq(sp.MatrixSymbol("mu_infty", 4, 1), large_mu, evaluate=False),
                   tuple(tr.steps),
                   Comparison(sp.Eq(sp.MatrixSymbol("mu_infty", 4, 1), printed, evaluate=False), agrees,
                              f"leading terms agree as {par} -> oo (difference -> 0); derived corrections: {corr}"),
                   ("characteristic-polynomial",))


def _rate_derived(model, poly, printed) -> Derived:
    par = parameter_of(model)
    rate = convergence_rate(model)
    tr = Trace(list(poly.steps))
    tr.record("identify", "Vieta: Q = (lambda + a)((lambda + b)^2 + w^2) gives b(a) and the parameter(a)",
              sp.Tuple(sp.Eq(sp.Symbol("b"), rate["b_of_a"]), sp.Eq(par, rate["parameter_of_a"])))
    tr.record("check", "a - b > 0 for all a > 0: the slowest non-rotation rate is b (the pair)", rate["a_minus_b"])
    tr.record("solve", "db/da = 0: a_m, b_max", sp.Tuple(rate["a_m"], rate["b_max"]))
    gm_eq = sp.Eq(sp.Symbol(f"{par}_m"), rate["parameter_m"])
    rel = abs(float(rate["parameter_m"] / printed) - 1)
    # the verdict is the ledger's (gamma-m-linear, with the paper's tolerance); here: equal or not
    return tr.done("gamma-m-linear", f"{model.name}: Sec. III B, {par}_m = {printed} (Fig. 4)", gm_eq,
                   Comparison(sp.Eq(sp.Symbol(f"{par}_m"), printed), sp.simplify(rate["parameter_m"] - printed) == 0,
                              f"linear theory: {par}_m = {sp.sstr(rate['parameter_m'])} = "
                              f"{float(rate['parameter_m']):.4f}, {rel:.0%} from {printed}"),
                   ("characteristic-polynomial",))


# --- generated numbers: the recipes (theory.compiled runs them through the cache) -------------------------

def closed_form_recipe(model: PlanarModel) -> dict:
    """Whether SymPy solves the characteristic polynomial in closed form: a model with one parameter, no delay
    or memory, whose Q is a cubic with one real root and a pair for every parameter > 0 (Cardano). A property
    of this step's result, not of a model's name: every model whose polynomial factors so gets the closed
    forms (exponents, x(t) frequencies, the tone table, the cubic)."""
    out = {"name": model.name, "closed_form": False, "reason": "", "modes": []}
    try:
        if model.has_memory:
            raise ModelError(f"model {model.name!r} has a memory term: its characteristic function is not a "
                             "polynomial")
        parameter_of(model)
        ok = cardano(model) is not None and one_real_and_a_pair(model)
        if not ok:
            raise ModelError("q^2/4 + p^3/27 changes sign: not one real root and a pair for every parameter > 0")
    except (ModelError, RuntimeError) as err:
        out["reason"] = str(err)
        return {"payload": out}
    out["closed_form"] = True
    out["modes"] = [names(model)[g] for g in GENERIC]
    return {"payload": out}


def exponents_recipe(model: PlanarModel, backend: str) -> dict:
    """parameter -> [mu of each mode] (Cardano), payload the mode names in that order."""
    ex = exponents(model)
    modes = list(ex)
    return {"functions": [((parameter_of(model),), [ex[m] for m in modes], backend, False)], "payload": modes}


def x_frequencies_recipe(model: PlanarModel, backend: str, sense: int = 1) -> dict:
    """parameter -> [|s + Im lambda/Omega| of each mode], payload the mode names (see x_frequencies)."""
    from rayleigh_walker.theory.steps.linearize import _orbit
    par = parameter_of(model)
    Wv = _orbit(model, sense).get(S.Omega, S.Omega)
    c = cardano(model, sense)
    nm = names(model)
    lams = {"real": c["real"], "rotation": sp.Integer(0), "pair+": c["pair+"], "pair-": c["pair-"]}
    return {"functions": [((par,), [sp.Abs(sense + sp.im(l / Wv)) for l in lams.values()], backend, False)],
            "payload": [nm[g] for g in lams]}


def cubic_recipe(model: PlanarModel) -> dict:
    """(parameter -> the coefficients of Q, highest first; parameter -> the Routh-Hurwitz quantities), math."""
    par = parameter_of(model)
    Q = factored(model)
    conds, _ = routh_hurwitz(model)
    return {"functions": [((par,), [Q.coeff_monomial(lam**k) for k in (3, 2, 1, 0)], "math", False),
                          ((par,), list(conds.values()), "math", False)]}


def _generated(spec: dict):
    """The callables of a recipe, generated here (uncached: theory.compiled caches the same recipes)."""
    return [sp.lambdify(a, e, modules=m, cse=c) for a, e, m, c in spec["functions"]]


@lru_cache(maxsize=None)
def lambdified_exponents(model: PlanarModel, backend: str = "numpy"):
    """parameter -> {mode: mu} generated from the exact roots (numpy: complex arrays; mpmath: mpc)
    (exponents_recipe; theory.compiled gives the same through the cache)."""
    if backend not in ("numpy", "mpmath"):
        raise ValueError(f"backend={backend!r}: allowed are 'numpy' and 'mpmath'")
    spec = exponents_recipe(model, backend)
    return named_values(_generated(spec)[0], spec["payload"], backend)


@lru_cache(maxsize=None)
def x_frequencies(model: PlanarModel, backend: str = "numpy", sense: int = 1):
    """parameter -> {mode: frequency of x(t)} in units of the orbital frequency, |s + Im lambda/Omega|.

    A mode e^{lambda t} of the co-rotating perturbation appears in x(t) = Re(R e^{i s Omega t}(1 + w)) at
    |s + Im lambda/Omega|: 1 for the real and rotation modes, 1 +- omega for the pair
    (x_frequencies_recipe; theory.compiled gives the same through the cache)."""
    spec = x_frequencies_recipe(model, backend, sense)
    fn, modes = _generated(spec)[0], spec["payload"]
    return lambda g: dict(zip(modes, fn(g)))
