"""Pipeline step 7: the tones of x(t) about a circular orbit, order by order (Sec. III D, Fig. 6(a,b)).

1. Complex rotating frame. With z = x + i y and zb = x - i y independent, the orbit of sense s, radius R
   and frequency Omega is z = R e^{i s T}(1 + w), zb = R e^{-i s T}(1 + wb) in the orbital time T = Omega t.
   The rows (z'' - (a_x + i a_y)) e^{-i s T}/(R Omega^2) and their conjugate are autonomous (equivariance);
   SymPy checks that no T is left. For the paper's model they are w'' + 2 i w' = Gamma (i + i w + w')
   (1 - |i + i w + w'|^2) and the conjugate row.
2. Order 1: M(s) (A, B)^T = 0 for (w_1, wb_1) = (A, B) e^{s T}; det M(s) is a constant times the
   characteristic polynomial (step 4) at lambda = Omega s, which is checked, so the exponents are 0 (the
   rotation) and the roots of Q, in units of Omega; eigenvectors (1, v(s)), v = -M_00/M_01 (v(0) = -1).
3. Order n: w_n = sum_m X_m a^m e^{s_m T} over combinations m = (m_0, m_f, m_+, m_-), |m| = n, of the
   rotation (0), the real root (f) and the pair (+, -), s_m = sum m_k s_k. The forcing F_m is the eps^n,
   a^m part of minus the nonlinear terms (the rows' Taylor polynomial in the jets, exact for a polynomial
   model); X_m = M(s_m)^{-1} F_m when s_m is not a root. The rotation z -> e^{i theta} z makes the
   rotation amplitude a_0 enter only as 1 + w = e^{eps a_0}(1 + w~): the m_0 > 0 parts are predicted from
   lower orders (this covers every exactly resonant combination) and checked against the order-n equation,
   which is the solvability (no secular term) condition.
4. Zero or not: each coefficient is evaluated with the roots at 50 digits at the model's default
   parameters and at a second point (each parameter times 3/85); |c| <= 1e-30 max(1, max|c|) at both
   counts as zero. A coefficient non-zero at one point is non-zero for all but isolated ones (analytic).
5. A term X_m a^m e^{s_m T} of w gives the tone e^{(i s + s_m) T} of x = Re(R e^{i s T}(1 + w)): frequency
   f = |s + Im s_m| (orbital units), decay d = -Re s_m. The wb parts are the conjugates (checked).
"""
from __future__ import annotations

import itertools
import math
from functools import lru_cache

import mpmath
import numpy as np
import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.steps.corotating import characteristic
from rayleigh_walker.theory.machinery.derived import Comparison, Derived, Trace, is_zero
from rayleigh_walker.theory.machinery.evaluate import tone_table as tone_table_evaluator
from rayleigh_walker.theory.machinery.expansion import MODE_NAMES, combos as _combos, conj_combo, expand as _expand, name_roots, null_vector, origin, rotation_free_roots
from rayleigh_walker.theory.models.planar import ModelError, PlanarModel
from rayleigh_walker.theory.steps.roots import asymptotics, cardano, names, parameter_of

T = S.tau                              # the orbital time Omega t (the paper's t for its model)
lam = S.lam
l_f, l_p, l_m = sp.symbols("lambda_f lambda_+ lambda_-")
MODE_LAMBDAS = (sp.Integer(0), l_f, l_p, l_m)
AMPS = sp.symbols("a_0 a_f a_+ a_-")
s_sym = sp.Symbol("s")
w, wb = sp.Function("w"), sp.Function("wb")
JW = sp.symbols("w w' w''")          # jets of w: w, w', w''
JB = sp.symbols("wb wb' wb''")       # jets of wb
JETS = JW + JB
DPS = 50
ZERO_TOL = mpmath.mpf(10) ** -30
SECOND_POINT = sp.Rational(3, 85)    # the second test point: every parameter times this


def _jets(expr):
    """Replace w, w', w'' (and wb's) of T by plain symbols, highest derivative first."""
    for f, js in ((w, JW), (wb, JB)):
        expr = expr.subs(f(T).diff(T, 2), js[2]).subs(f(T).diff(T), js[1]).subs(f(T), js[0])
    return expr


def _collapse(e):
    """Expand and combine exponentials bottom-up, so that e^{iT} e^{-iT} cancels inside functions too."""
    if e.is_Atom:
        return e
    e = e.func(*[_collapse(a) for a in e.args])
    if e.is_Add or e.is_Mul or e.is_Pow:
        return sp.powsimp(sp.expand(e), combine="exp")
    return e


def _orbit(model, sense):
    from rayleigh_walker.theory.steps.linearize import _orbit as closed
    return closed(model, sense)


@lru_cache(maxsize=None)
def rotating_frame(model: PlanarModel, sense: int = 1, at: tuple | None = None, free: bool = False):
    """(trace, (res_w, res_wb)): the rotating-frame rows, autonomous, in the jets (exact, not truncated).

    at: (R, Omega, parameter point) as numbers, for an orbit without a closed form (found by numerics at that
    point); else the closed form, with the parameters as symbols; free: R and Omega left as symbols (the
    generated rows of theory.compiled)."""
    if model.has_delay:
        raise ModelError(f"model {model.name!r} has a delay: the tone expansion is for ODE models")
    orb = {} if free else _orbit(model, sense) if at is None else {S.R: at[0], S.Omega: at[1]}
    R, W = orb.get(S.R, S.R), orb.get(S.Omega, S.Omega)
    fix = {} if at is None else dict(zip(model.symbols, at[2]))    # a numeric orbit belongs to one point
    tr = Trace()
    tr.premise(f"model {model.name}: x'' = a(x, v), sense {sense:+d}, orbit R = {sp.sstr(R)}, Omega = {sp.sstr(W)}",
               sp.Tuple(*model.acceleration))
    e = sp.exp(sp.I * sense * T)
    z, zb = R * e * (1 + w(T)), R / e * (1 + wb(T))
    zd, zbd = W * z.diff(T), W * zb.diff(T)
    sub = {model.position[0]: (z + zb) / 2, model.position[1]: (z - zb) / (2 * sp.I),
           model.velocity[0]: (zd + zbd) / 2, model.velocity[1]: (zd - zbd) / (2 * sp.I)}
    ax, ay = (a.subs(fix).subs(sub, simultaneous=True) for a in model.acceleration)
    rows = [(W**2 * z.diff(T, 2) - (ax + sp.I * ay)) / (e * R * W**2),
            (W**2 * zb.diff(T, 2) - (ax - sp.I * ay)) * e / (R * W**2)]
    tr.record("substitute", "z = x + i y = R e^{i s T}(1 + w), zb = R e^{-i s T}(1 + wb), T = Omega t; rows "
              "(z'' - (a_x + i a_y)) e^{-i s T}/(R Omega^2) and (zb'' - (a_x - i a_y)) e^{i s T}/(R Omega^2)",
              sp.Tuple(*rows))
    polynomial = all(a.is_polynomial(*model.state) for a in model.acceleration)
    res = [sp.expand(_jets(_collapse(r.doit()))) if polynomial else _jets(r.doit()) for r in rows]
    if not any(r.has(T) for r in res):
        tr.record("simplify", "the phases cancel: the rows do not depend on T (rotation equivariance)", sp.Tuple(*res))
        return tr, tuple(res)
    # the phases sit in sums SymPy does not cancel; the rows are T-free by equivariance (step 1, proved), so
    # take them at T = 0, and spot-check at two other times (numbers for the jets and the parameters)
    at0 = [sp.powsimp(r.subs(T, 0)) for r in res]
    rng = [sp.Rational(3, 7), sp.Rational(-2, 9), sp.Rational(1, 5), sp.Rational(4, 11), sp.Rational(-1, 3),
           sp.Rational(2, 13)]
    jets = [complex(a) + 1j * complex(b) for a, b in zip(rng, rng[::-1])]
    pars = list(model.symbols) + [q for q in (S.R, S.Omega) if any(r.has(q) for r in res)]
    spot = {S.R: mpmath.mpf(7) / 5, S.Omega: mpmath.mpf(9) / 11}       # any orbit: the identity holds for all
    worst = 0.0
    with mpmath.workdps(30):
        for r in res:
            f = sp.lambdify(JETS + (T,) + tuple(pars), r, modules="mpmath")
            p = [spot[k] if k in spot else mpmath.mpf(str(model.parameters[k])) for k in pars]
            v0 = f(*jets, 0, *p)
            for tv in (mpmath.mpf(1) / 3, mpmath.mpf(-17) / 5):
                worst = max(worst, float(abs(f(*jets, tv, *p) - v0)))
    if worst > 1e-20:
        raise RuntimeError(f"rotating-frame rows of {model.name} depend on T: {worst:.3g}")
    tr.record("simplify", "the rows do not depend on T (rotation equivariance, proved in step 1); taken at T = 0, "
              f"spot-checked at T = 1/3, -17/5 (largest difference {worst:.1e})", sp.Tuple(*at0))
    return tr, tuple(at0)


def _taylor_jets(e, N, dps=DPS):
    """e if it is a polynomial in the jets, else its Taylor polynomial in the jets to total degree N:
    sum over monomials j^alpha of (d^alpha e)(0)/alpha!. Where e has no symbol but the jets (a numeric
    orbit) the derivatives are mpmath.diff's at dps digits (SymPy's nested derivatives of a Bessel or
    square-root row grow too fast); otherwise SymPy differentiates."""
    if e.is_polynomial(*JETS):
        return sp.expand(e)
    monomials = sorted((a for a in itertools.product(range(N + 1), repeat=6) if sum(a) <= N), key=sum)
    out = sp.Integer(0)
    if not (e.free_symbols - set(JETS)):
        f = sp.lambdify(JETS, e, modules="mpmath")
        with mpmath.workdps(dps):
            for alpha in monomials:
                c = mpmath.diff(f, (0,) * 6, alpha) / sp.prod([math.factorial(a) for a in alpha])
                c = mpmath.mpc(c)
                if abs(c) > mpmath.mpf(10) ** (-dps + 10):
                    val = sp.Float(mpmath.nstr(c.real, dps), dps) + sp.I * sp.Float(mpmath.nstr(c.imag, dps), dps)
                    out += val * sp.prod([j**a for j, a in zip(JETS, alpha)])
        return sp.expand(out)
    zero = {j: 0 for j in JETS}
    derivs = {(0,) * 6: e}
    for alpha in monomials:
        if sum(alpha):
            k = next(i for i, a in enumerate(alpha) if a)
            below = tuple(a - (i == k) for i, a in enumerate(alpha))
            derivs[alpha] = sp.diff(derivs[below], JETS[k])
        val = sp.simplify(derivs[alpha].subs(zero))
        if val != 0:
            out += val / sp.prod([sp.factorial(a) for a in alpha]) * sp.prod([j**a for j, a in zip(JETS, alpha)])
    return sp.expand(out)


@lru_cache(maxsize=None)
def operator(model: PlanarModel, N: int = 3, sense: int = 1, at: tuple | None = None):
    """Linear operator M(s) (2x2), the nonlinear parts N (degree >= 2 in the jets), det M, checks."""
    _, res = rotating_frame(model, sense, at)
    M = sp.zeros(2, 2)
    nonlin = []
    for r, e in enumerate(res):
        e = _taylor_jets(e, N)
        Pl = sp.Poly(e, *JETS)
        const = Pl.coeff_monomial(1)
        if at is None and not is_zero(const):
            raise RuntimeError(f"the circle is not a solution of {model.name}: constant term {const}")
        if at is not None and abs(complex(sp.N(const))) > 1e-20:
            raise RuntimeError(f"the numeric orbit {at} of {model.name} is not a solution: constant term {const}")
        lin = sp.Integer(0)
        for c, js in enumerate((JW, JB)):
            for k, j in enumerate(js):
                co = Pl.coeff_monomial(j)
                M[r, c] += co * s_sym**k
                lin += co * j
        nonlin.append(sp.expand(e - lin - const))
    det = sp.expand(M.det())
    if at is not None:                   # a numeric orbit: checked numerically against its roots (numeric_roots)
        return {"M": M, "N": tuple(nonlin), "det": det, "ratio": None}
    W = _orbit(model, sense).get(S.Omega, S.Omega)
    char = characteristic(model, sense).subs(lam, W * s_sym)
    ratio = sp.simplify(sp.cancel(det / char))
    if ratio.has(s_sym):
        raise RuntimeError(f"det M(s) is not proportional to the characteristic polynomial: ratio {ratio}")
    return {"M": M, "N": tuple(nonlin), "det": det, "ratio": ratio}


def eigen_ratio(model, l, N=3, sense=1):
    """wb/w of the linear mode e^{l T}: v(l) = -M_00(l)/M_01(l)."""
    M = operator(model, N, sense)["M"]
    return sp.cancel(-M[0, 0].subs(s_sym, l) / M[0, 1].subs(s_sym, l))


def exponent(m) -> sp.Expr:
    """s_m = sum m_k lambda_k (lambda_0 = 0)."""
    return sp.Add(*[mk * lk for mk, lk in zip(m, MODE_LAMBDAS)])


@lru_cache(maxsize=None)
def _nonlinear_terms(model, N, sense, at=None):
    out = []
    for r, e in enumerate(operator(model, N, sense, at)["N"]):
        for monom, coeff in sp.Poly(e, *JETS).terms():
            out.append((r, tuple(i for i, k in enumerate(monom) for _ in range(k)), coeff))
    return tuple(out)


@lru_cache(maxsize=None)
def expansion(model: PlanarModel, N: int = 3, sense: int = 1):
    """Symbolic order-by-order solution, in the parameters and the symbols lambda_f, lambda_+, lambda_-."""
    M = operator(model, N, sense)["M"]
    return _expand(N, MODE_LAMBDAS, lambda s: M.subs(s_sym, s).tolist(), lambda l: eigen_ratio(model, l, N, sense),
                   _nonlinear_terms(model, N, sense), sp.Integer(1), sp.Integer(0))


def _mp(expr, dps=DPS):
    """A SymPy number as an mpmath mpc at dps digits."""
    v = sp.N(expr, dps + 5)
    return mpmath.mpc(mpmath.mpf(str(sp.re(v))), mpmath.mpf(str(sp.im(v))))


def default_points(model: PlanarModel):
    """The two parameter points of the zero tests: the defaults, and each default times SECOND_POINT."""
    base = tuple(sp.nsimplify(v, rational=True) for v in model.parameters.values())
    return (base, tuple(v * SECOND_POINT for v in base))


@lru_cache(maxsize=None)
def numeric_roots(model: PlanarModel, point: tuple, sense: int = 1, dps: int = DPS, at: tuple | None = None):
    """(s_f, s_+, s_-): the roots other than the rotation, in units of Omega, at the parameter point, from the
    characteristic polynomial's coefficients (corotating) and mpmath polyroots at dps digits.

    Checked: the constant coefficient vanishes (the rotation root) and the rest is one real root and a
    complex pair (Im s_+ > 0)."""
    from rayleigh_walker.theory.steps.corotating import lambdified_coefficients
    orb = _orbit(model, sense) if at is None else {S.R: at[0], S.Omega: at[1]}
    vals = dict(zip(model.symbols, point))
    if at is not None and tuple(point) != tuple(at[2]):
        raise ValueError(f"the numeric orbit {at[:2]} belongs to {at[2]}, not {point}")
    with mpmath.workdps(dps + 20):
        Rm = _mp(sp.sympify(orb.get(S.R, S.R)).subs(vals), dps + 20).real
        Wm = _mp(sp.sympify(orb.get(S.Omega, S.Omega)).subs(vals), dps + 20).real
        co = lambdified_coefficients(model, sense)(Rm, Wm, *[_mp(v, dps + 20).real for v in point])
        who = f"model {model.name!r} at {point}"
        rts = rotation_free_roots(co, Wm, dps, mpmath.mpf(10) ** (-dps), who)
    return name_roots(rts, dps, who)


@lru_cache(maxsize=None)
def numeric_expansion(model: PlanarModel, point: tuple, N: int = 3, sense: int = 1, dps: int = DPS,
                      at: tuple | None = None):
    """The recursion with mpmath numbers at the parameter point (exact numbers), roots at dps digits."""
    M = operator(model, N, sense, at)["M"]
    vals = dict(zip(model.symbols, point))
    with mpmath.workdps(dps):
        lams = (mpmath.mpc(0),) + numeric_roots(model, point, sense, dps, at)
        Mf = sp.lambdify(s_sym, M.subs(vals).tolist(), modules="mpmath")

        def M_of(s):
            return [[mpmath.mpc(v) for v in row] for row in Mf(s)]

        v_of = null_vector(M_of, f"model {model.name!r}")
        terms = [(r, f, _mp(c.subs(vals), dps)) for r, f, c in _nonlinear_terms(model, N, sense, at)]
        sol = _expand(N, lams, M_of, v_of, terms, mpmath.mpc(1), mpmath.mpc(0))
        return lams, M_of, sol


@lru_cache(maxsize=None)
def classify(model: PlanarModel, N: int = 3, sense: int = 1, points: tuple | None = None, at: tuple | None = None):
    """Numerical verdicts for every combination up to order N (see the module docstring, item 4).

    Returns {n: {m: dict(forcing, A, B, residual, divisor, A_nonzero, B_nonzero, present)}}, values per
    test point (mpmath, 50 digits). residual = |M(s) X - F|/scale (0 when X solves the order-n equation);
    divisor = min_k |s_m - lambda_k| over the roots (0: exactly resonant).
    """
    points = default_points(model) if points is None else points
    out = {n: {m: {"forcing": {}, "A": {}, "B": {}, "residual": {}, "divisor": {}} for m in _combos(n)}
           for n in range(1, N + 1)}
    for g in points:
        lams, M_of, sol = numeric_expansion(model, g, N, sense, at=at)
        with mpmath.workdps(DPS):
            for n, terms in sol.items():
                for m, (Fw, Fb, A, B) in terms.items():
                    rec = out[n][m]
                    sm = sum(mk * lk for mk, lk in zip(m, lams))
                    (m00, m01), (m10, m11) = M_of(sm)
                    r1, r2 = m00 * A + m01 * B - Fw, m10 * A + m11 * B - Fb
                    rec["forcing"][g] = max(abs(Fw), abs(Fb))
                    rec["A"][g], rec["B"][g] = A, B
                    rec["residual"][g] = max(abs(r1), abs(r2)) / max(1, abs(Fw), abs(Fb), abs(A), abs(B))
                    rec["divisor"][g] = min(abs(sm - lk) for lk in lams)
    for n, terms in out.items():
        for key in ("A", "B"):
            big = {g: max(1, max(abs(r[key][g]) for r in terms.values())) for g in points}
            for r in terms.values():
                r[key + "_nonzero"] = any(abs(r[key][g]) > ZERO_TOL * big[g] for g in points)
        for r in terms.values():
            r["present"] = r["A_nonzero"]
    return out


@lru_cache(maxsize=None)
def symbolic_check(model: PlanarModel, n: int = 2):
    """Largest relative difference between the symbolic order-n coefficients (lambdified, exact Cardano
    roots) and the numeric recursion: the numeric verdicts are those of the symbolic expressions."""
    par = parameter_of(model)
    sym = expansion(model, n)[n]
    keys = [m for m in sorted(sym) if m[0] == 0]
    fn = sp.lambdify((par, l_f, l_p, l_m), [sym[m][2] for m in keys] + [sym[m][3] for m in keys],
                     modules="mpmath", cse=True)
    c = cardano(model)
    worst = mpmath.mpf(0)
    with mpmath.workdps(DPS):
        for g in default_points(model):
            _, _, num = numeric_expansion(model, g, n)
            roots = tuple(_mp(c[k].subs(par, g[0]), DPS + 10) for k in ("real", "pair+", "pair-"))
            vals = fn(mpmath.mpf(g[0].p) / g[0].q, *roots)
            ref = [num[n][m][2] for m in keys] + [num[n][m][3] for m in keys]
            worst = max(worst, max(abs(a - b) / max(1, abs(b)) for a, b in zip(vals, ref)))
    return worst


def tone_rule(s, evaluate: bool = False, sense: int = 1):
    """(frequency, decay) in x(t) = Re(R e^{i s T}(1 + w)) of a term e^{s_m T} of w: (|s + Im s_m|, -Re s_m).

    evaluate=False keeps the expression tree as built (for lambdify); True lets SymPy simplify."""
    if s == 0:
        return sp.Integer(1), sp.Integer(0)
    return (sp.Abs(sense + sp.im(s, evaluate=evaluate), evaluate=evaluate),
            sp.re(sp.expand(-s), evaluate=evaluate))


@lru_cache(maxsize=None)
def _root_exprs(model):
    """(0, s_f, s_+, s_-) in closed form (Cardano, units of Omega), for a one-parameter cubic model."""
    c = cardano(model)
    W = _orbit(model, 1).get(S.Omega, S.Omega)
    return (sp.Integer(0), c["real"] / W, c["pair+"] / W, c["pair-"] / W)


def tone_exprs(model, m):
    """(frequency, decay) of the combination m as SymPy expressions in the parameter (exact roots)."""
    return tone_rule(sp.Add(*[mk * rk for mk, rk in zip(m, _root_exprs(model))]))


@lru_cache(maxsize=None)
def family_form(N: int = 3):
    """Frequency and decay of the families (0, 0, n, 0), n = 1..N, with lambda_+- = -b +- i omega.

    Returns (frequencies, decays, omega, b): tone_rule of s = n lambda_+, with omega, b > 0 symbols."""
    om, b = sp.symbols("omega b", positive=True)
    sub = {l_p: -b + sp.I * om, l_m: -b - sp.I * om}
    fs, ds = [], []
    for n in range(1, N + 1):
        f, d = tone_rule(exponent((0, 0, n, 0)).subs(sub), evaluate=True)
        fs.append(f)
        ds.append(sp.expand(d))
    return tuple(fs), tuple(ds), om, b


@lru_cache(maxsize=None)
def tone_table(model: PlanarModel, N: int = 3):
    """Tones of x(t) at orders 1..N: [{order, combination, origin, frequency_expr, decay_expr, rotation}].

    Only combinations with a non-zero amplitude in w_n are listed. `rotation` is True when m_0 > 0:
    the term is the phase factor e^{eps a_0} times a lower-order term (same tone as that term).
    """
    cls = classify(model, N)
    rows = []
    for n in range(1, N + 1):
        for m, rec in sorted(cls[n].items()):
            if not rec["present"]:
                continue
            f, d = tone_exprs(model, m)
            rows.append({"order": n, "combination": m, "origin": origin(m), "frequency_expr": f,
                         "decay_expr": d, "rotation": m[0] > 0})
    return rows


def tone_recipe(model, N: int, backend: str):
    """(rows, spec): the tone table and the two functions to generate for it, lambdified in two
    stages: the exact roots s_k(parameter) (Cardano), then (|1 + Im s_m|, -Re s_m) as functions of the roots.
    Composed, this is frequency_expr and decay_expr of `tone_table` (compiling the roots once keeps it fast).
    spec is [(args, exprs, modules, cse)] for theory.machinery.codegen."""
    if backend not in ("numpy", "mpmath"):
        raise ValueError(f"backend={backend!r}: allowed are 'numpy' and 'mpmath'")
    par = parameter_of(model)
    rows = tone_table(model, N)
    ls = sp.symbols("l_f l_p l_m")
    pairs = [sp.Tuple(*tone_rule(sum(mk * lk for mk, lk in zip(r["combination"][1:], ls)))) for r in rows]
    spec = [((par,), list(_root_exprs(model)[1:]), backend, False), (ls, pairs, backend, False)]
    return rows, spec


def lambdified_tones(model: PlanarModel, N: int = 3, backend: str = "numpy"):
    """parameter -> [{order, combination, origin, frequency, decay, rotation}] sorted by order, then frequency.

    numpy: the parameter a float, values floats; mpmath: values mpf at the current mpmath precision. Generated
    here from tone_recipe; theory.compiled gives the same through the cache."""
    rows, spec = tone_recipe(model, N, backend)
    roots_fn, fns = (sp.lambdify(a, e, modules=m, cse=c) for a, e, m, c in spec)
    return tone_table_evaluator(rows, roots_fn, fns, backend)


# --- asymptotic limits of each tone family --------------------------------------------------------

def _leading(expr, par, regime):
    """Dominant terms of a Laurent polynomial in the parameter (largest power as -> oo, smallest as -> 0)."""
    expr = sp.expand(expr)
    if expr == 0:
        return expr
    terms = sp.Add.make_args(expr)
    pw = [sp.degree(t * par**40, par) - 40 for t in terms]
    best = max(pw) if regime == "large" else min(pw)
    return sp.Add(*[t for t, p in zip(terms, pw) if p == best])


def _series_limits(model, m):
    """(frequency, decay) of family m from the asymptotic roots, parameter -> oo ('large') and 0 ('small')."""
    par = parameter_of(model)
    asy = asymptotics(model)
    nm = names(model)
    out = {}
    for regime in ("large", "small"):
        a = asy[regime]
        lam_k = (sp.Integer(0), a[nm["real"]], a[nm["pair+"]], a[nm["pair-"]])
        s = sp.expand(sum(mk * lk for mk, lk in zip(m, lam_k)))
        im_s, re_s = sp.expand(sp.im(s)), sp.expand(sp.re(s))
        f0 = sp.limit(1 + im_s, par, sp.oo if regime == "large" else 0)
        sign = 1 if f0 >= 0 else -1
        out[regime] = {"frequency_limit": sp.Abs(f0), "frequency_series": sp.expand(sign * (1 + im_s)),
                       "decay_series": sp.expand(-re_s), "decay_leading": _leading(-re_s, par, regime)}
    return out


@lru_cache(maxsize=None)
def family_limits(model: PlanarModel, N: int = 3):
    """{(m_f, m_+, m_-): limits} for every tone family present up to order N (m_0 dropped)."""
    fams = sorted({r["combination"][1:] for r in tone_table(model, N)})
    return {fam: _series_limits(model, (0,) + fam) for fam in fams}


def paper_comparison(model: PlanarModel, g: float | None = None, N: int = 3):
    """At parameter g (default: the parameter of the model's printed tones): the n lambda_+ family 1 + n omega
    and the tones nearest the printed ones (the model's paper form 'tones-measured': {'parameter',
    'parameter_text', 'frequencies'})."""
    printed = (model.paper_forms or {}).get("tones-measured", {"parameter": None, "frequencies": ()})
    g = printed["parameter"] if g is None else g
    if g is None:
        raise ModelError(f"model {model.name!r}: no printed tones to compare with; give the parameter value g")
    tones = [t for t in lambdified_tones(model, N, "numpy")(g) if not t["rotation"]]
    fam = {n: next(t["frequency"] for t in tones if t["combination"] == (0, 0, n, 0)) for n in range(1, N + 1)}
    nearest = []
    for p in printed["frequencies"]:
        t = min(tones, key=lambda t: abs(t["frequency"] - p))
        nearest.append({"paper": p, **t})
    return {"families": fam, "nearest": nearest}


def truncated_series(model: PlanarModel, g, amplitudes, N: int = 3):
    """Numeric twin of the expansion: (t, eps) -> jets (w, w', w'', wb, wb', wb'') of sum_{n<=N} eps^n w_n.

    g: the parameter (converted to a Rational); amplitudes: (a_0, a_f, a_+, a_-), complex (independent, the
    complexified problem) or satisfying the reality conditions (then wb = conj(w))."""
    lams, _, sol = numeric_expansion(model, (sp.nsimplify(g),), N)
    amps = [complex(a) for a in amplitudes]
    terms = []
    for n, d in sol.items():
        for m, (_, _, A, B) in d.items():
            c = np.prod([a**k for a, k in zip(amps, m)])
            s = complex(sum(mk * lk for mk, lk in zip(m, lams)))
            terms.append((n, s, complex(A) * c, complex(B) * c))

    def jets(t, eps):
        out = np.zeros(6, dtype=complex)
        for n, s, A, B in terms:
            e = eps**n * np.exp(s * t)
            out += e * np.array([A, A * s, A * s * s, B, B * s, B * s * s])
        return out
    return jets


def real_amplitudes(model: PlanarModel, g, a_0: float, a_f: float, c_plus: complex):
    """Amplitudes (a_0, a_f, a_+, a_-) giving a real perturbation (wb = conj(w)) at order 1.

    Rotation: w = a_0, wb = -a_0 needs a_0 = i theta; real root: B = v_f a_f = conj(a_f), a_f = rho e^{i phi}
    with e^{-2 i phi} = v_f; pair: a_+ = c_plus, a_- = conj(v_+ c_plus)."""
    lams, M_of, _ = numeric_expansion(model, (sp.nsimplify(g),), 1)
    v = []
    for l in lams:
        (m00, m01), _ = M_of(l)
        v.append(complex(-m00 / m01))
    phi = -np.angle(v[1]) / 2
    return (1j * a_0, a_f * np.exp(1j * phi), complex(c_plus), np.conj(v[2] * c_plus))


# =================================================================================================
# derive()
# =================================================================================================

@lru_cache(maxsize=None)
def derive(model: PlanarModel, N: int = 3) -> dict[str, Derived]:
    """Labelled results: 'rotating-frame', 'tones-order-1' .. 'tones-order-N' (the exponents present at each
    order) and, for a one-parameter model with the paper's printed f_n^+, 'tones-order-n'."""
    if N < 3:
        raise ValueError(f"N={N}: the expansion needs N >= 3")
    out = {}
    tr0, res = rotating_frame(model)
    rf = tr0.done("rotating-frame", f"{model.name}: Sec. III D, the equation in the frame rotating with the circular "
                  "orbit", sp.Eq(sp.Matrix([0, 0]), sp.Matrix(res), evaluate=False), premises=("circular-orbit",))
    out[rf.label] = rf
    op = operator(model, N)
    cls = classify(model, N)
    pts = default_points(model)
    sol = expansion(model, 2)      # symbolic order 2 (the display below); orders >= 3 numeric
    base = Trace(list(tr0.steps))
    base.record("linearise", "order eps: M(s) (A, B) = 0 for (w_1, wb_1) = (A, B) e^{sT}; M(s) =", op["M"])
    base.record("identify", f"det M(s) = ({sp.sstr(op['ratio'])}) P(Omega s), P the co-rotating characteristic "
                "polynomial: exponents 0, lambda_f, lambda_+, lambda_- (units of Omega)",
                sp.Mul(op["ratio"], sp.Symbol("P(Omega s)"), evaluate=False))
    base.record("solve", "eigenvectors (1, v(lambda)), v = -M_00/M_01", sp.Tuple(
        *[sp.Eq(sp.Symbol(f"v_{nm}"), eigen_ratio(model, lk, N)) for nm, lk in zip(MODE_NAMES, MODE_LAMBDAS)]))
    ptxt = ", ".join(sp.sstr(p) for p in pts)
    for n in range(1, N + 1):
        tr = Trace(list(base.steps))
        keys = sorted(cls[n])
        if n > 1:
            tr.record("expand", f"order eps^{n}: forcing = -(eps^{n} part of the nonlinear terms) by monomial a^m, "
                      f"{len(keys)} combinations m = (m_0, m_f, m_+, m_-)", sp.Integer(len(keys)))
            ex = (0, 0, n, 0)
            tr.record("collect", f"e.g. the forcing of a_+^{n} e^{{{n} lambda_+ T}} (w row)",
                      sp.factor(sol[2][ex][0]) if n == 2 else sp.Symbol(f"F_{n}lambda_+"))
        zero_forced = [m for m in keys if not cls[n][m]["A_nonzero"]]
        present = [m for m in keys if cls[n][m]["present"]]
        res_worst = max(float(cls[n][m]["residual"][g]) for m in keys for g in pts)
        if res_worst > 1e-25:
            raise RuntimeError(f"order {n}: the solution misses the order-n equation by {res_worst}")
        if n > 1:
            div = {m: min(float(cls[n][m]["divisor"][g]) for g in pts) for m in keys if m[0] == 0}
            tr.record("solve", f"m_0 = 0: X_m = M(s_m)^(-1) F_m; smallest |s_m - root| at the parameter points "
                      f"{ptxt}: {min(div.values()):.3g} (non-resonant: finite response)", sp.Float(min(div.values()), 6))
            tr.record("solve", "m_0 > 0: X_m from 1 + w = e^{eps a_0}(1 + w~) (covers the resonant s_m = 0, "
                      f"lambda_k); order-{n} equation residual <= {res_worst:.1e} (solvable: no secular term)",
                      sp.Float(res_worst, 3))
        tr.record("check", f"|A_m| at 50 digits at the parameter points {ptxt}; zero below 1e-30 x max: "
                  f"absent {[origin(m) for m in zero_forced]}", sp.Tuple(*[sp.Tuple(*m) for m in zero_forced]))
        conj_ok = all(cls[n][m]["A_nonzero"] == cls[n][conj_combo(m)]["B_nonzero"] for m in keys)
        tr.record("check", f"A_m != 0 iff B_(m*) != 0 (wb carries the conjugate tones): {conj_ok}",
                  sp.true if conj_ok else sp.false)
        if not conj_ok:
            raise RuntimeError(f"order {n}: the w and wb tones are not conjugate")
        svec = sp.Matrix([exponent(m) for m in present])
        tr.record("identify", f"combinations present at order {n}", sp.Tuple(*[sp.Tuple(*m) for m in present]))
        eq = sp.Eq(sp.MatrixSymbol(f"s_{n}", len(present), 1), svec, evaluate=False)
        d = tr.done(f"tones-order-{n}", f"{model.name}: Sec. III D and Fig. 6(b): exponents s = sum m_k lambda_k in "
                    f"w_{n}", eq, premises=("rotating-frame", "characteristic-polynomial"))
        out[d.label] = d
    forms = model.paper_forms or {}
    if "tones-order-n" in forms:
        out["tones-order-n"] = _families_derived(model, N, base, forms["tones-order-n"])
    return out


def _families_derived(model, N, base, printed) -> Derived:
    """The n lambda_+ family, every family's limits, and the paper's f_n^+ (Sec. III D)."""
    par = parameter_of(model)
    tr = Trace(list(base.steps))
    chk = float(symbolic_check(model, 2))
    tr.record("check", f"order-2 symbolic amplitudes (lambdified, exact roots) = numeric recursion to {chk:.1e}",
              sp.Float(chk, 3))
    lim = family_limits(model, N)
    for fam, li in lim.items():
        tr.record("series", f"family {origin((0,) + fam)}: {par} -> oo f = {sp.sstr(li['large']['frequency_series'])}"
                  f", d ~ {sp.sstr(li['large']['decay_leading'])}; {par} -> 0 f -> "
                  f"{sp.sstr(li['small']['frequency_limit'])}, d ~ {sp.sstr(li['small']['decay_leading'])}",
                  sp.Tuple(li["large"]["frequency_limit"], li["small"]["frequency_limit"]))
    fam_f, fam_d, om, b = family_form(N)
    tr.record("identify", "lambda_+- = -b +- i omega, omega = Im lambda_+ (Cardano), b = -Re lambda_+; the "
              "combination (0, 0, n, 0) gives f = |1 + Im(n lambda_+)|, d = -Re(n lambda_+)",
              sp.Tuple(sp.Eq(om, sp.im(_root_exprs(model)[2], evaluate=False)), sp.Tuple(*fam_f), sp.Tuple(*fam_d)))
    eqn = sp.Eq(sp.MatrixSymbol("f_n", N, 1), sp.Matrix(fam_f), evaluate=False)
    paper_fn = sp.Matrix([printed(n) for n in range(1, N + 1)])
    inf = sp.Matrix([lim[(0, n, 0)]["large"]["frequency_limit"] for n in range(1, N + 1)])
    same_n = [n for n in range(1, N + 1) if sp.simplify(inf[n - 1] - paper_fn[n - 1]) == 0]
    measured = model.paper_forms["tones-measured"]
    pc = paper_comparison(model, measured["parameter"], N)
    near = "; ".join(f"nearest to {t['paper']:.3f}: {t['origin']} at {t['frequency']:.4f}" for t in pc["nearest"])
    detail = ("derived f_n = " + sp.sstr(sp.Tuple(*fam_f)) + " -> " + ", ".join(sp.sstr(v) for v in inf) + " = "
              + ", ".join(f"{float(v):.4f}" for v in inf)
              + "; printed n + sqrt(n+1) = " + ", ".join(f"{float(v):.4f}" for v in paper_fn)
              + f"; at {par} = {measured['parameter_text']}: " + ", ".join(f"{v:.4f}" for v in pc["families"].values())
              + f" (limits agree at n = {same_n if same_n else 'none'}); {near}")
    tr.record("compare", detail, inf)
    return tr.done("tones-order-n", f"{model.name}: Sec. III D: f_n^+ = n + sqrt(n + 1), n = 2, 3 (Fig. 6(b))", eqn,
                   Comparison(sp.Eq(sp.MatrixSymbol("f_n", N, 1), paper_fn, evaluate=False), len(same_n) == N, detail),
                   premises=tuple(f"tones-order-{n}" for n in range(1, N + 1)))
