"""The path-memory model of Oza, Rosales & Bush (JFM 2013), which the paper cites for its Rayleigh form.

Model (SI units):

    m x'' + D x' = -m g grad h(x, t) - kappa x,
    h(X, t) = (A/T_F) integral_0^oo J_0(k_F |X - x(t - sigma)|) exp(-sigma/T_M) d sigma,   T_M = T_F Me.

Parameters: m [kg], D [kg/s], A [m], k_F [1/m], T_F [s], Me (memory), kappa [N/m], g [m/s^2]. Derived here
(each a small step with its provenance):

* the wave force: SymPy's gradient under the integral sign, F = (m g A k_F/T_F) integral J_1(k_F |d|) d/|d|
  exp(-sigma/T_M) d sigma, d = x(t) - x(t - sigma), directed from the past path to the drop;
* the dimensionless groups (lengths 1/k_F, times T_M): kappa_M X'' + X' + chi X = beta integral ...,
  kappa_M = m/(D T_M), beta = m g A k_F^2 T_M^2/(D T_F), chi = kappa T_M/D;
* free walking: the memory integral in closed form (SymPy), u = k_F T_M V with
  u^2 = (2 beta - 1 - sqrt(1 + 4 beta))/2, walking iff beta > 2, i.e. Me > Me_W = sqrt(2 D/(m g A k_F^2 T_F));
* the low-memory expansion of the force along any path (x(t - sigma) as a Taylor series): the terms in
  v (T_M^2), the acceleration a (T_M^3, an added mass), |v|^2 v and the jerk (T_M^4), and beyond; kept to
  the Rayleigh form it is the paper's Eq. (2) with m -> m + m_a, and has the appendix's form
  gamma_0 V (1 - V^2/V_0^2); the next terms relative to the last kept ones are (5/6) u^2 (quintic over
  cubic) and Omega T_M (jerk over added mass on an orbit: the memory length over the curvature radius);
* circular orbits: the pipeline's balances (theory.steps.circular, on models/builtin/path_memory.py) as exact memory
  integrals in psi = Omega sigma/2, the tangential one integrated by parts to a J_0 form, whose straight-line
  limit is the free-walking balance;
* the prefactor a = R omega/V_free (omega^2 = kappa/m) exactly, and as the low-memory series: its leading
  term is the added mass m_a/m of the radial force ("the radial term");
* the co-rotating linearisation (the pipeline's step, theory.steps.corotating, memory version): a transcendental
  characteristic function with memory integrals, with the rotation root lambda = 0; and its short-memory
  limit against the characteristic polynomial of the Rayleigh reduction.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Comparison, Derived, Trace, compare, is_zero

D = sp.Symbol("D", positive=True)                  # drag coefficient [kg/s]
A = sp.Symbol("A", positive=True)                  # wave amplitude [m]
Me = sp.Symbol("Me", positive=True)                # memory parameter
g = sp.Symbol("g", positive=True)                  # gravity [m/s^2]
sigma = sp.Symbol("sigma", positive=True)          # the lag t - s [s]
T_M = S.T_F * Me                                   # memory time
kappa_M = sp.Symbol("kappa_M", positive=True)      # m/(D T_M)
beta = sp.Symbol("beta", positive=True)            # m g A k_F^2 T_M^2/(D T_F)
chi = sp.Symbol("chi", positive=True)              # kappa T_M/D
u = sp.Symbol("u", positive=True)                  # k_F T_M V, the dimensionless speed
Me_W = sp.Symbol("Me_W", positive=True)
m_a = sp.Symbol("m_a", positive=True)              # added mass
eps = sp.Symbol("varepsilon", positive=True)       # Omega T_M, memory length over curvature radius
a_pref = sp.Symbol("a", positive=True)             # R omega/V_free
R, Omega, V = S.R, S.Omega, S.V
S.LATEX_NAMES.update({D: "D", A: "A", Me: r"\mathrm{Me}", sigma: r"\sigma", kappa_M: r"\kappa_M", beta: r"\beta",
                      chi: r"\chi", Me_W: r"\mathrm{Me}_W", m_a: "m_a", eps: r"\varepsilon"})

X1, X2 = sp.symbols("X_1 X_2", real=True)          # field point
x, y, vx, vy = sp.symbols("x y v_x v_y", real=True)          # x(t), x'(t)
xs, ys = sp.symbols("x_s y_s", real=True)                    # x(t - sigma)
PARAMS = (S.m, D, A, S.k_F, S.T_F, Me, S.kappa, g)
STATE = (x, y, vx, vy)
LAGGED = (xs, ys)
#: the coefficient of the memory force, m g A k_F/T_F [N/s]
C_WAVE = S.m * g * A * S.k_F / S.T_F


def weight():
    return sp.exp(-sigma / T_M)


# --- the model -------------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _force_trace():
    tr = Trace()
    h = tr.premise("path-memory field h(X, t) = (A/T_F) integral_0^oo J_0(k_F |X - x(t - sigma)|) exp(-sigma/T_M) "
                   "d sigma, x(t - sigma) = (x_s, y_s), T_M = T_F Me; force -m g grad_X h at X = x(t)",
                   sp.Integral(A / S.T_F * sp.besselj(0, S.k_F * sp.sqrt((X1 - xs) ** 2 + (X2 - ys) ** 2)) * weight(),
                               (sigma, 0, sp.oo)))
    g_ = tr.apply("differentiate", "grad_X h under the integral sign (its limits do not depend on X)",
                  lambda e: sp.Matrix([e.function.diff(X1), e.function.diff(X2)]), h)
    F = tr.apply("substitute", "at the drop X = x(t); F = -m g grad h: the integrand of the force",
                 lambda e: (-S.m * g * e.subs({X1: x, X2: y})).applyfunc(sp.simplify), g_)
    b = tr.apply("identify", "the force per unit mass without its weight exp(-sigma/T_M): the memory integrand b",
                 lambda e: (e / (S.m * weight())).applyfunc(sp.simplify), F)
    return tr, b


def memory_kernel() -> sp.Matrix:
    """b(x, x_s) = (g A k_F/T_F) J_1(k_F |d|) d/|d|, d = x - x_s (derived): x'' gets integral b exp(-sigma/T_M)."""
    return _force_trace()[1]


#: the stated drop (SI): a drop of radius 0.4 mm in 20 cS silicone oil with the magnitudes of Oza et al. (2013)
def _drop() -> dict:
    import math
    return {S.m: 2.54e-7, D: 1.99e-6, A: 2.48e-6, S.k_F: 2 * math.pi / 4.75e-3, S.T_F: 0.025, Me: 20.0,
            S.kappa: 1e-6, g: 9.81}


@lru_cache(maxsize=None)
def model():
    """The path-memory model as a PlanarModel, the pipeline's input (the built-in 'path-memory' is this
    object): m x'' + D x' = -m g grad h - kappa x with the derived memory integrand, at the stated drop."""
    from rayleigh_walker.theory.models.planar import PlanarModel
    drop = _drop()
    return PlanarModel(
        name="path-memory",
        position=(x, y), velocity=(vx, vy),
        acceleration=tuple((-S.kappa * c - D * v) / S.m for c, v in zip((x, y), (vx, vy))),
        parameters={s: drop[s] for s in PARAMS},
        memory=tuple(memory_kernel()), lagged=LAGGED, lag=sigma, weight=weight(),
        description="the path-memory (integro-differential) model of Oza et al. (2013) in a harmonic well",
        units="SI: m, s, kg",
        # orbits are sought up to 3 lambda_F, at speeds up to 1.05 times the bound V^2 <= 2 m g A/(D T_F) of the
        # tangential balance (D V^2 = (m g A/T_F)(1 - I_0), I_0 >= -1), at the values given
        search={"radius": (0.0, 6 * sp.pi / S.k_F), "speed": (0.0, 1.05 * sp.sqrt(2 * S.m * g * A / (D * S.T_F)))},
        latex_names={D: "D", A: "A", Me: r"\mathrm{Me}", S.kappa: r"\kappa", S.k_F: "k_F", S.T_F: "T_F",
                     sigma: r"\sigma", xs: r"x(t-\sigma)", ys: r"y(t-\sigma)"},
    )


@lru_cache(maxsize=None)
def force() -> Derived:
    tr, b = _force_trace()
    tr = Trace(list(tr.steps))
    d = sp.Matrix([x - xs, y - ys])
    rho = sp.sqrt(d.dot(d))
    target = sp.besselj(1, S.k_F * rho) * d / rho * g * A * S.k_F / S.T_F
    ok = all(is_zero(e) for e in (b - target))
    tr.record("check", f"b = (g A k_F/T_F) J_1(k_F |d|) d/|d| with d = x - x_s, from the past path to the drop: {ok}",
              target)
    if not ok:
        raise RuntimeError(f"path-memory integrand is not of the J_1 form: {b}")
    eq = sp.Eq(sp.Symbol("F"), sp.Integral(S.m * target * weight(), (sigma, 0, sp.oo)), evaluate=False)
    return tr.done("path-memory-force", "Oza et al. (2013): the wave force -m g grad h of the path memory",
                   eq, premises=())


@lru_cache(maxsize=None)
def groups() -> Derived:
    """The dimensionless groups: lengths in 1/k_F, times in T_M; the equation divided by D/(k_F T_M)."""
    tr = Trace()
    terms = sp.Tuple(S.m / (S.k_F * T_M**2), D / (S.k_F * T_M), S.kappa / S.k_F, C_WAVE * T_M)
    tr.premise("x = X/k_F, t = T_M t', sigma = T_M sigma': m x'' + D x' + kappa x = m integral b w d sigma has the "
               "coefficients (inertia, drag, spring, memory force) of X'', X', X and integral J_1(|X - X_s|) ... "
               "e^{-sigma'} d sigma'", terms)
    scaled = tr.apply("divide", "by the drag coefficient D/(k_F T_M)",
                      lambda e: sp.Tuple(*[sp.simplify(c * S.k_F * T_M / D) for c in e]), terms)
    if scaled[1] != 1:
        raise RuntimeError(f"the drag term does not scale to 1: {scaled}")
    eq = sp.Eq(sp.Tuple(kappa_M, beta, chi), sp.Tuple(scaled[0], scaled[3], scaled[2]))
    return tr.done("path-memory-groups", "Oza et al. (2013): kappa_M X'' + X' + chi X = beta integral J_1(|X - X_s|) "
                   "(X - X_s)/|X - X_s| e^{-sigma} d sigma", eq, premises=("path-memory-force",))


def group_values():
    """{kappa_M, beta, chi: expressions in the SI parameters}."""
    lhs, rhs = groups().equation.lhs, groups().equation.rhs
    return dict(zip(lhs, rhs))


# --- free walking --------------------------------------------------------------------------------

@lru_cache(maxsize=None)
def _free_trace():
    tr = Trace()
    b = memory_kernel()
    t = S.t
    walk = {x: V * t, y: 0, xs: V * (t - sigma), ys: 0}
    bt = tr.premise("free walking x(t) = V t e_x: the memory integrand on the straight path (d = V sigma e_x)",
                    b.subs(walk).applyfunc(sp.simplify))
    if not is_zero(bt[1]):
        raise RuntimeError(f"straight walking has a normal force {bt[1]}")
    integral = tr.apply("integrate", "the tangential memory integral in closed form (SymPy), sigma = T_M z",
                        lambda e: sp.simplify(T_M * sp.integrate(e[0].subs(sigma, T_M * sp.Symbol("z", positive=True))
                                                                 * sp.exp(-sp.Symbol("z", positive=True)),
                                                                 (sp.Symbol("z", positive=True), 0, sp.oo))), bt)
    bal = tr.apply("substitute", "tangential balance D V = m integral b w, in u = k_F T_M V, divided by D/(k_F T_M)",
                   lambda e: sp.simplify((S.m * e - D * V).subs(V, u / (S.k_F * T_M)) * S.k_F * T_M / D), integral)
    bal = tr.apply("substitute", "the group beta", lambda e: sp.simplify(e.subs(A, sp.solve(
        sp.Eq(beta, group_values()[beta]), A)[0])), bal)
    w = sp.Symbol("w", positive=True)
    poly = tr.apply("substitute", "w = sqrt(1 + u^2), u^2 = w^2 - 1; times u", lambda e: sp.factor(sp.simplify(
        (e * u).subs(sp.sqrt(u**2 + 1), w).subs(u**2, w**2 - 1))), bal)
    roots = [r for r in sp.solve(poly, w) if r != 1]
    roots = [r for r in roots if sp.N(r.subs(beta, 3)) > 1]
    if len(roots) != 1:
        raise RuntimeError(f"free walking: no unique root w > 1 of {poly}: {roots}")
    u2 = tr.apply("solve", "w (w + 1) = beta for the root w > 1 (w = 1 is rest); u^2 = w^2 - 1",
                  lambda _: sp.simplify(sp.expand(roots[0] ** 2 - 1)), None)
    return tr, bal, u2


@lru_cache(maxsize=None)
def free_speed() -> Derived:
    tr, bal, u2 = _free_trace()
    tr = Trace(list(tr.steps))
    u_expr = sp.sqrt(u2)
    printed = sp.sqrt(2 * beta - 1 - sp.sqrt(1 + 4 * beta)) / sp.sqrt(2)
    tr.record("identify", "V = u/(k_F T_M)", sp.Eq(V, u_expr / (S.k_F * T_M)))
    eq = sp.Eq(u, u_expr)
    return tr.done("path-memory-free-speed", "Oza et al. (2013): free walking speed u = k_F T_M V",
                   eq, compare(eq, sp.Eq(u, printed), "identical to the form of Oza et al. (2013), "
                                                     "u = (2 beta - 1 - sqrt(1 + 4 beta))^(1/2)/sqrt(2)"),
                   ("path-memory-groups",))


def free_balance():
    """The straight-walking tangential balance as f(u, beta) = 0 (closed form, derived)."""
    return _free_trace()[1]


@lru_cache(maxsize=None)
def walking_threshold() -> Derived:
    _, _, u2 = _free_trace()
    tr = Trace()
    tr.premise("free speed u^2(beta) (path-memory-free-speed): walking needs u^2 > 0", u2)
    b_w = tr.apply("solve", "u^2 = 0 for beta", lambda e: sp.solve(sp.Eq(e, 0), beta), u2)
    if list(b_w) != [2]:
        raise RuntimeError(f"walking threshold: u^2 = 0 at beta = {b_w}, expected one root")
    tr.record("check", "u^2 > 0 just above (beta = 2.01) and u^2 < 0 just below (1.99): walking iff beta > 2",
              sp.Tuple(u2.subs(beta, sp.Rational(201, 100)).evalf(), u2.subs(beta, sp.Rational(199, 100)).evalf()))
    me = tr.apply("solve", "beta(Me) = 2 for Me (the group beta = m g A k_F^2 T_F Me^2/D)",
                  lambda _: [r for r in sp.solve(sp.Eq(group_values()[beta], 2), Me) if r.is_positive][0], None)
    return tr.done("path-memory-walking-threshold", "Oza et al. (2013): walking threshold beta = 2",
                   sp.Eq(Me_W, me), premises=("path-memory-free-speed",))


# --- the low-memory expansion ---------------------------------------------------------------------

v1, v2, a1, a2, j1, j2, s1, s2 = sp.symbols("v_1 v_2 a_1 a_2 j_1 j_2 s_1 s_2", real=True)


@lru_cache(maxsize=None)
def _low_trace(order: int = 6):
    """The force along a general path, to T_M^order: x(t - sigma) = x - v sigma + a sigma^2/2 - j sigma^3/6 + s sigma^4/24."""
    tr = Trace()
    d = sp.Matrix([v1, v2]) * sigma - sp.Matrix([a1, a2]) * sigma**2 / 2 + sp.Matrix([j1, j2]) * sigma**3 / 6 \
        - sp.Matrix([s1, s2]) * sigma**4 / 24
    tr.premise("a general path near t: d = x(t) - x(t - sigma) = v sigma - a sigma^2/2 + j sigma^3/6 - s sigma^4/24 "
               "(v, a, j, s: velocity, acceleration, jerk, snap at t)", d)
    zz = sp.Symbol("zeta", positive=True)
    ser = tr.apply("series", "J_1(zeta)/zeta about zeta = 0 (the integrand is k_F d J_1(k_F |d|)/(k_F |d|))",
                   lambda _: sp.series(sp.besselj(1, zz) / zz, zz, 0, order + 1).removeO(), None)
    rho2 = sp.expand(d.dot(d))

    def truncate(e, top=order - 1):
        P = sp.Poly(sp.expand(e), sigma)
        return sp.Add(*[c * sigma**k for (k,), c in P.terms() if k <= top])

    def integrand(_):
        # the J_1 series is a polynomial in zeta^2 = k_F^2 |d|^2, and |d|^2 one in sigma: the product's powers
        # of sigma, truncated as they are formed (d starts at sigma^1), are its series
        sq = sp.Poly(ser, zz)
        total = sp.zeros(2, 1)
        power = sp.S.One
        for n in range(0, order + 1, 2):
            cn = sq.coeff_monomial(zz**n)
            if n:
                power = truncate(power * rho2 * S.k_F**2, order - 2)
            if cn != 0 and power != 0:
                total += (cn * power * d).applyfunc(truncate)
        return (C_WAVE * S.k_F * total).applyfunc(sp.expand)
    trunc = tr.apply("series", f"the force integrand m b in powers of sigma, to sigma^{order - 1}", integrand, None)
    p_ = sp.Symbol("p", integer=True, nonnegative=True)
    mom = sp.gamma(p_ + 1) * T_M ** (p_ + 1)
    checks = [sp.simplify(sp.integrate(sigma**k * weight(), (sigma, 0, sp.oo)) - mom.subs(p_, k)) for k in (0, 3)]
    if any(c != 0 for c in checks):
        raise RuntimeError(f"moment formula fails: {checks}")
    F = tr.apply("integrate", "term by term with integral_0^oo sigma^p exp(-sigma/T_M) d sigma = p! T_M^(p+1) "
                 "(SymPy, checked at p = 0 and 3)",
                 lambda e: e.applyfunc(lambda c: sp.expand(sum(c.coeff(sigma, k) * sp.factorial(k) * T_M ** (k + 1)
                                                               for k in range(order)))), trunc)
    return tr, F


def _vec_coeff(F, pattern):
    """The scalar c with F = c * pattern + (the rest), pattern a 2-vector of monomials in v, a, j."""
    return sp.simplify(sp.Poly(F[0], v1, v2, a1, a2, j1, j2, s1, s2).coeff_monomial(pattern))


@lru_cache(maxsize=None)
def low_memory_coefficients():
    """{name: expression}: gamma_w (of v), m_a (of -a), c_3 (of -|v|^2 v), c_j (of j), c_5 (of |v|^4 v)."""
    _, F = _low_trace()
    return {"gamma_w": _vec_coeff(F, v1), "m_a": -_vec_coeff(F, a1), "c_3": -_vec_coeff(F, v1**3),
            "c_j": _vec_coeff(F, j1), "c_5": _vec_coeff(F, v1**5)}


@lru_cache(maxsize=None)
def low_memory() -> dict[str, Derived]:
    """'path-memory-low-memory' (the Rayleigh form, compared with Eq. (2) and the appendix) and
    'path-memory-next-terms' (the ratios of the first dropped terms to the last kept ones)."""
    from rayleigh_walker.theory.paper.dimensionless import dimensional_premise
    tr, F = _low_trace()
    tr = Trace(list(tr.steps))
    c = low_memory_coefficients()
    tr.record("collect", "coefficients: gamma_w of v, -m_a of a, -c_3 of |v|^2 v, c_j of j, c_5 of |v|^4 v (checked "
              "isotropic: the y-row has the same ones)", sp.Tuple(*[sp.Eq(sp.Symbol(k), v) for k, v in c.items()]))
    vv = sp.Matrix([v1, v2])
    aa = sp.Matrix([a1, a2])
    jj = sp.Matrix([j1, j2])
    speed2 = v1**2 + v2**2
    kept = c["gamma_w"] * vv - c["m_a"] * aa - c["c_3"] * speed2 * vv + c["c_j"] * jj
    check_rows = [sp.expand(F[i].subs({s1: 0, s2: 0}) - kept[i]) for i in range(2)]
    # what is left at T_M^4 and below must be nothing: the rest is of order T_M^5 and higher
    low = [sp.expand(sp.series(e.subs(Me, sp.Symbol("delta_M") * Me), sp.Symbol("delta_M"), 0, 5).removeO())
           for e in check_rows]
    if not all(e == 0 for e in low):
        raise RuntimeError(f"the expansion has unidentified terms at T_M^4 or below: {low}")
    gamma_0 = sp.simplify(c["gamma_w"] - D)
    V0 = sp.sqrt(sp.simplify(gamma_0 / c["c_3"]))
    tr.record("identify", "with the drag: F_p = -D v + F = gamma_0 v (1 - |v|^2/V_0^2) - m_a a + c_j j + O(T_M^5), "
              "gamma_0 = gamma_w - D, V_0^2 = gamma_0/c_3",
              sp.Tuple(sp.Eq(S.gamma_0, gamma_0), sp.Eq(S.V_0, V0), sp.Eq(m_a, c["m_a"])))
    # Eq. (2) from it: (m + m_a) dV/dt = -kappa r + gamma_0 V (1 - V^2/V_0^2): omega^2 = kappa/(m + m_a),
    # T_V = (m + m_a)/gamma_0
    M = S.m + m_a
    prem = dimensional_premise()
    Xs, Ys = sp.symbols("X Y")
    Vx, Vy = sp.symbols("V_x V_y")
    # the reduced equation in the paper's variables: dV/dt = (-kappa r + gamma_0 V (1 - V^2/V_0^2))/(m + m_a)
    r_vec = sp.Matrix([Xs, Ys])
    V_vec = sp.Matrix([Vx, Vy])
    reduced = (-S.kappa * r_vec + S.gamma_0 * V_vec * (1 - (Vx**2 + Vy**2) / S.V_0**2)) / M
    eq2 = _paper_eq2(prem, Xs, Ys, Vx, Vy).subs({S.omega: sp.sqrt(S.kappa / M), S.T_V: M / S.gamma_0})
    agree = all(is_zero(e) for e in (reduced - eq2))
    tr.record("compare", "Eq. (2), dV/dt = -omega^2 r - (1/T_V) V((V/V_0)^2 - 1), with omega^2 = kappa/(m + m_a) and "
              f"T_V = (m + m_a)/gamma_0, equals the reduced equation: {agree}", sp.Tuple(*reduced))
    eq = sp.Eq(sp.Symbol("F_p"), S.gamma_0 * sp.Symbol("V") * (1 - sp.Symbol("V") ** 2 / S.V_0**2)
               - m_a * sp.Symbol("a"), evaluate=False)
    detail = ("the expansion to T_M^4 without the jerk term is Eq. (2) with the mass m + m_a (an added mass "
              "m_a = m g A k_F^2 T_M^3/(2 T_F), absent from Eq. (2) and from the appendix) and has the appendix's "
              "form gamma_0 V (1 - V^2/V_0^2), gamma_0 = m g A k_F^2 T_M^2/(2 T_F) - D (wave anti-damping minus "
              "drag, as the appendix's k_F T_F C h_0/2 - mu_0)") if agree else "the reduced equation differs from Eq. (2)"
    low_d = tr.done("path-memory-low-memory", "Sec. III A: the Rayleigh form from the integro-differential model",
                    eq, Comparison(sp.Eq(sp.Symbol("dV/dt"), sp.Tuple(*eq2)), agree, detail),
                    ("path-memory-force",))
    # the next terms
    tr2 = Trace(list(tr.steps))
    quintic = sp.simplify(c["c_5"] * sp.Symbol("V") ** 4 / (c["c_3"] * sp.Symbol("V") ** 2))
    quintic_u = sp.simplify(quintic.subs(sp.Symbol("V"), u / (S.k_F * T_M)))
    tr2.record("divide", "quintic over cubic at speed V: c_5 V^4/(c_3 V^2), in u = k_F T_M V", quintic_u)
    jerk = sp.simplify(c["c_j"] / c["m_a"])
    tr2.record("divide", "jerk over added mass on a circle (|j| = Omega |a|): c_j Omega/m_a, in eps = Omega T_M",
               sp.simplify(jerk * Omega / T_M * T_M))
    ratios = sp.Tuple(quintic_u, sp.simplify(jerk * Omega).subs(Omega, eps / T_M))
    nxt = tr2.done("path-memory-next-terms", "the first dropped terms over the last kept ones: quintic/cubic "
                   "(5/6) u^2 and jerk/added mass eps = Omega T_M", sp.Eq(sp.Tuple(sp.Symbol("r_u"), sp.Symbol("r_eps")),
                                                                      ratios), premises=("path-memory-low-memory",))
    return {"path-memory-low-memory": low_d, "path-memory-next-terms": nxt}


def _paper_eq2(prem, Xs, Ys, Vx, Vy):
    """Eq. (2)'s right-hand side (theory.paper.dimensionless.dimensional_premise) with X(t), X'(t) -> plain symbols."""
    t = S.t
    from rayleigh_walker.theory.paper.dimensionless import X, Y
    sub = {X(t).diff(t): Vx, Y(t).diff(t): Vy}
    rhs = prem.rhs.subs(sub).subs({X(t): Xs, Y(t): Ys})
    return sp.Matrix(rhs)


def rayleigh_reduction():
    """{gamma_0, V_0, m_a, T_V, omega_M}: the Rayleigh reduction's coefficients in the SI parameters
    (T_V = (m + m_a)/gamma_0 is the time of Eq. (2) for the reduced mass; omega_M^2 = kappa/(m + m_a))."""
    c = low_memory_coefficients()
    gamma_0 = sp.simplify(c["gamma_w"] - D)
    V0 = sp.sqrt(sp.simplify(gamma_0 / c["c_3"]))
    M = S.m + c["m_a"]
    return {"gamma_0": gamma_0, "V_0": V0, "m_a": c["m_a"], "T_V": sp.simplify(M / gamma_0),
            "omega_M": sp.sqrt(S.kappa / M)}


# --- circular orbits -----------------------------------------------------------------------------

psi = sp.Symbol("psi", real=True)                  # Omega sigma/2
S.LATEX_NAMES[psi] = r"\psi"


def half_angle(expr):
    """An integrand on the circle in psi = Omega sigma/2 (no cancellation in 1 - cos(Omega sigma) near sigma = 0):
    sin(Omega sigma) = 2 sin psi cos psi, cos(Omega sigma) = 1 - 2 sin^2 psi, |d| = 2 R |sin psi|, and |sin psi|
    -> sin psi, which is exact because every term is even in sin psi (J_0, J_2 even; J_1(k|d|)/|d| even).
    The caller checks the result numerically (`check_half_angle`)."""
    Sv, Cv = sp.Symbol("S_psi", real=True), sp.Symbol("C_psi", real=True)
    e = expr.subs(sigma, 2 * psi / Omega)
    e = e.subs({sp.sin(2 * psi): 2 * Sv * Cv, sp.cos(2 * psi): 1 - 2 * Sv**2})
    e = e.replace(lambda f: isinstance(f, sp.Pow) and f.base.has(Sv) and not f.exp.is_integer,
                  lambda f: sp.Pow(sp.factor(sp.expand(f.base).subs(Cv**2, 1 - Sv**2)), f.exp))
    e = sp.powdenest(sp.expand_power_base(e, force=True), force=True)
    e = e.replace(sp.Abs, lambda a: a)
    e = e.subs({Sv: sp.sin(psi), Cv: sp.cos(psi)}).subs(psi, Omega * sigma / 2)
    return e


def check_half_angle(original, rewritten, points: int = 8) -> bool:
    """original == rewritten at random (R, Omega, sigma) with sin(Omega sigma/2) of both signs (30 digits)."""
    import random

    import mpmath
    rng = random.Random(7)
    syms = sorted((original.free_symbols | rewritten.free_symbols) - {sigma}, key=str)
    f_a = sp.lambdify(syms + [sigma], original, modules="mpmath")
    f_b = sp.lambdify(syms + [sigma], rewritten, modules="mpmath")
    with mpmath.workdps(30):
        for i in range(points):
            vals = {s_: mpmath.mpf(rng.uniform(0.4, 1.7)) for s_ in syms}
            w_ = vals.get(Omega, 1)
            t = (0.3 + 2.2 * i / points) * 2 * mpmath.pi / w_ * mpmath.mpf(rng.uniform(0.9, 1.1))
            args = [vals[s_] for s_ in syms] + [t]
            a_, b_ = complex(f_a(*args)), complex(f_b(*args))
            if abs(a_ - b_) > 1e-20 * max(1.0, abs(a_)):
                return False
    return True


@lru_cache(maxsize=None)
def _orbit_trace():
    from rayleigh_walker.theory.steps.circular import balance
    tr, _ = _force_trace()
    tr = Trace(list(tr.steps))
    b = balance(model(), 1)
    tr.premise("circular orbit x = R (cos Omega t, sin Omega t): the pipeline's radial and tangential balances "
               "(theory.steps.circular, memory model; equivariance proved by symmetry)", sp.Tuple(b.radial, b.tangential))
    integrands, loc = [], []
    for bal in (b.radial, b.tangential):
        terms = sp.Add.make_args(sp.expand(bal.subs(V, R * Omega)))
        (I,) = [t for t in terms if t.has(sp.Integral)]
        if not isinstance(I, sp.Integral):
            raise RuntimeError(f"the memory term of a balance is not one integral: {I}")
        integrands.append(S.m * I.function)
        loc.append(sp.simplify(-S.m * sp.Add(*[t for t in terms if not t.has(sp.Integral)])))
    half = [sp.expand(half_angle(e)) for e in integrands]
    ok = all(check_half_angle(e, h) for e, h in zip(integrands, half))
    tr.record("substitute", "times -m, V = R Omega; the integrands in psi = Omega sigma/2 (|d| = 2 R |sin psi|; "
              f"checked at 8 points of either sign of sin psi: {ok})", sp.Tuple(*half))
    if not ok:
        raise RuntimeError("half-angle form of the orbit balances does not match")
    return tr, loc, half


@lru_cache(maxsize=None)
def orbit_balances() -> Derived:
    """'path-memory-orbit-balances': kappa R = m R Omega^2 + F_r and D R Omega = F_t, F exact memory integrals;
    the tangential one integrated by parts to D (R Omega)^2 = (m g A/T_F)(1 - (1/T_M) integral J_0 e^{-sigma/T_M})."""
    tr, loc, (fr, ft) = _orbit_trace()
    tr = Trace(list(tr.steps))
    ps = Omega * sigma / 2
    arg = 2 * S.k_F * R * sp.sin(ps)
    Fr = sp.Integral(fr, (sigma, 0, sp.oo))
    Ft = sp.Integral(ft, (sigma, 0, sp.oo))
    tr.record("identify", "radial: kappa R = m R Omega^2 + F_r; tangential: D R Omega = F_t (the local parts "
              "-m a_local on the circle)", sp.Tuple(*loc))
    if not (is_zero(loc[0] - (S.kappa * R - S.m * R * Omega**2)) and is_zero(loc[1] - D * R * Omega)):
        raise RuntimeError(f"local parts of the balances: {loc}")
    dJ0 = sp.diff(sp.besselj(0, arg), sigma)
    target = -S.k_F * R * Omega * sp.besselj(1, arg) * sp.cos(ps)
    by_parts = is_zero(dJ0 - target)
    tr.record("differentiate", f"d/d sigma J_0(2 k_F R sin psi) = -k_F R Omega J_1(2 k_F R sin psi) cos psi: {by_parts}",
              dJ0)
    w = weight()
    want_ft = C_WAVE * sp.besselj(1, arg) * sp.cos(ps) * w
    same = is_zero(ft - want_ft)
    if not (by_parts and same):
        raise RuntimeError("tangential integrand is not C J_1 cos psi e^{-sigma/T_M}")
    J0form = sp.Eq(D * (R * Omega) ** 2, S.m * g * A / S.T_F * (1 - sp.Integral(sp.besselj(0, arg) * w, (sigma, 0, sp.oo))
                                                               / T_M))
    tr.record("integrate", "by parts, J_0(0) = 1 at sigma = 0 and e^{-sigma/T_M} -> 0: integral J_1 cos psi w = "
              "(1 - (1/T_M) integral J_0 w)/(k_F R Omega); times R Omega", J0form)
    # the straight-line limit: R -> oo at fixed V = R Omega (the chord 2 R sin(V sigma/(2R)) -> V sigma)
    lim_arg = sp.limit(arg.subs(Omega, V / R), R, sp.oo)
    z = sp.Symbol("z", positive=True)
    closed = sp.simplify(sp.integrate(sp.besselj(0, lim_arg.subs(sigma, T_M * z)) * sp.exp(-z), (z, 0, sp.oo)))
    straight = J0form.rhs.subs(sp.Integral(sp.besselj(0, arg) * w, (sigma, 0, sp.oo)), T_M * closed) \
        - J0form.lhs.subs(Omega, V / R)
    A_of_beta = sp.solve(sp.Eq(beta, group_values()[beta]), A)[0]
    scaled = sp.simplify((straight * S.k_F**2 * T_M**2 / D).subs(A, A_of_beta).subs(V, u / (S.k_F * T_M)))
    agree = is_zero(scaled - u * free_balance())
    tr.record("check", f"R -> oo at V = R Omega: the chord argument -> {sp.sstr(lim_arg)}, the J_0 integral in closed "
              f"form T_M {sp.sstr(closed)}: u times the free-walking balance (path-memory-free-speed): {agree}", scaled)
    eq = sp.Eq(sp.Tuple(S.kappa * R, D * R * Omega), sp.Tuple(S.m * R * Omega**2 + Fr, Ft))
    return tr.done("path-memory-orbit-balances", "Oza et al. (2013); Sec. II B: circular orbits of the path memory "
                   "(radial and tangential balances, exact memory integrals)", eq,
                   Comparison(J0form, agree, "the tangential balance in J_0 form; its straight-line limit is the "
                              "free-walking balance" if agree else "the straight-line limit differs from free walking"),
                   ("path-memory-force", "circular-orbit"))


def orbit_integrands():
    """(radial, tangential) force integrands m b . (e_r, e_t) e^{-sigma/T_M} on the orbit, in sigma (half-angle)."""
    return _orbit_trace()[2]


# --- the prefactor a = R omega/V_free ------------------------------------------------------------

z_ = sp.Symbol("z", positive=True)                 # sigma/T_M
s_ = sp.Symbol("s", positive=True)                 # Laplace variable


def _bessel_taylor(n: int, arg_series, order: int):
    """J_n(arg) as a series in eps, arg = u z + delta(eps): sum_k delta^k/k! J_n^(k)(u z) (SymPy's Bessel
    derivatives), truncated at eps^order. (SymPy's own series does not expand a Bessel function whose
    argument depends on the expansion variable this way.)"""
    w_ = sp.Symbol("w_arg", positive=True)
    base = sp.expand(arg_series.subs(eps, 0))
    delta = sp.expand(arg_series - base)
    out, term = sp.S.Zero, sp.besselj(n, w_)
    for k in range(order // 2 + 1):
        if k:
            term = sp.diff(term, w_)
        out += sp.expand(delta**k / sp.factorial(k)) * term.subs(w_, base)
    return sp.expand(sp.series(out, eps, 0, order + 1).removeO())


@lru_cache(maxsize=None)
def _laplace(n: int):
    return sp.laplace_transform(sp.besselj(n, u * z_), z_, s_, noconds=True)


def _moment_integral(expr):
    """integral_0^oo expr e^{-z} dz for expr a sum of z^p J_n(u z) (times factors free of z), in closed form:
    (-1)^p d^p/ds^p of the Laplace transform of J_n(u z) at s = 1."""
    total = sp.S.Zero
    for t in sp.Add.make_args(sp.expand(expr)):
        if t == 0:
            continue
        js = [f for f in t.atoms(sp.besselj) if f.has(z_)]
        if len(js) != 1:
            raise RuntimeError(f"moment of {t}: expected one Bessel factor in z")
        (J,) = js
        n = int(J.args[0])
        rest = sp.simplify(t / J)
        p = sp.degree(rest, z_)
        c = sp.simplify(rest / z_**p)
        if c.has(z_):
            raise RuntimeError(f"moment of {t}: not z^p J_n(u z)")
        total += c * (-1) ** p * sp.diff(_laplace(n), s_, p).subs(s_, 1)
    return sp.simplify(total)


@lru_cache(maxsize=None)
def prefactor() -> Derived:
    """'path-memory-prefactor': a = R omega/V_free exactly (memory integrals), and its low-memory series in
    eps = Omega T_M at fixed orbital speed u = k_F R Omega T_M:
    a = (u/u_0) sqrt(1 + (m_a/m) rho_r(u) + ...), the radial term (m_a/m)(1 + u^2)^(-3/2) first."""
    tr, loc, (fr, ft) = _orbit_trace()
    tr = Trace(list(tr.steps))
    Fr = sp.Integral(fr, (sigma, 0, sp.oo))
    exact = R / V * sp.sqrt(Omega**2 + Fr / (S.m * R))
    tr.record("identify", "omega^2 = kappa/m = Omega^2 + F_r/(m R) (radial balance): a = R omega/V_free exactly",
              sp.Eq(a_pref, exact))
    # dimensionless: sigma = T_M z, Omega = eps/T_M, R = u/(k_F eps)
    dimless = {sigma: T_M * z_, Omega: eps / T_M, R: u / (S.k_F * eps)}
    chord = sp.expand(sp.series(2 * u / eps * sp.sin(eps * z_ / 2), eps, 0, 6).removeO())
    sin_half = sp.expand(sp.series(sp.sin(eps * z_ / 2), eps, 0, 6).removeO())
    fr_dl = sp.simplify(fr.subs(dimless) * T_M / C_WAVE * sp.exp(z_))     # per C_WAVE T_M, without e^{-z}
    want = sp.besselj(1, 2 * u / eps * sp.sin(eps * z_ / 2)) * sp.sin(eps * z_ / 2) * T_M
    if not is_zero(sp.simplify(fr_dl - want)):
        raise RuntimeError(f"radial integrand in z: {fr_dl}")
    ser = tr.apply("series", "F_r/(C T_M) = integral J_1((2u/eps) sin(eps z/2)) sin(eps z/2) e^{-z} dz, sigma = T_M z, "
                   "eps = Omega T_M, u = k_F R Omega T_M: the integrand to eps^3 (Taylor of J_1 about u z)",
                   lambda _: sp.expand(sp.series(_bessel_taylor(1, chord, 3) * sin_half, eps, 0, 4).removeO()), None)
    Fr_ser = tr.apply("integrate", "term by term, integral z^p J_n(u z) e^{-z} dz = (-1)^p d^p/ds^p L[J_n(u z)](1)",
                      lambda e: sp.expand(sum(_moment_integral(e.coeff(eps, k)) * eps**k for k in range(4))), ser)
    # F_r/(m R Omega^2) with m R Omega^2 = m u eps/(k_F T_M^2): (C k_F T_M^3/m) Fr_ser/(u eps)
    ratio = sp.expand(Fr_ser / (u * eps))          # times 2 m_a/m, since C k_F T_M^3 = 2 m_a
    lead = sp.simplify(2 * ratio.coeff(eps, 0))
    nxt = sp.simplify(2 * ratio.coeff(eps, 2))
    rho0 = sp.simplify(lead)
    tr.record("identify", "F_r/(m R Omega^2) = (m_a/m)(rho_0(u) + rho_2(u) eps^2 + O(eps^4)), m_a = C k_F T_M^3/2 the added "
              "mass of the low-memory expansion: the radial term", sp.Tuple(rho0, nxt))
    # the orbital speed against the free speed: u^2 = beta (1 - integral J_0((2u/eps) sin(eps z/2)) e^{-z} dz)
    I0 = sp.expand(sp.series(_bessel_taylor(0, chord, 2), eps, 0, 3).removeO())
    I0s = sp.expand(sum(_moment_integral(I0.coeff(eps, k)) * eps**k for k in range(3)))
    Gf = sp.expand(u**2 - beta * (1 - I0s))
    G0, G2 = Gf.coeff(eps, 0), Gf.coeff(eps, 2)
    du = sp.simplify(-G2 / sp.diff(G0, u))
    tr.record("solve", "the tangential balance u^2 = beta (1 - I_0(u, eps)) to eps^2: u = u_0 + eps^2 delta_u(u_0), "
              "delta_u = -G_2/G_0'", sp.Eq(sp.Symbol("delta_u"), du))
    series = sp.sqrt(1 + m_a / S.m * (rho0 + nxt * eps**2)) * (1 + du / u * eps**2)
    tr.record("identify", "a = (u/u_0) sqrt(1 + F_r/(m R Omega^2)) = sqrt(1 + (m_a/m)(rho_0 + rho_2 eps^2)) "
              "(1 + (delta_u/u) eps^2) + O(eps^4): leading term sqrt(1 + (m_a/m) rho_0(u)), the radial term",
              series)
    check = is_zero(rho0 - (1 + u**2) ** sp.Rational(-3, 2))
    eq = sp.Eq(a_pref, exact)
    return tr.done("path-memory-prefactor", "Sec. II B, Bush et al. (2014): the prefactor a = R omega/V_0 of the path "
                   "memory, exact and as the low-memory series", eq,
                   Comparison(sp.Eq(a_pref, series), check,
                              "the leading term is the radial wave force of the orbit, an added mass m_a/m times "
                              "(1 + u^2)^(-3/2), m_a = m g A k_F^2 T_M^3/(2 T_F); a = sqrt(1 + m_a/m) as u -> 0"
                              if check else f"leading radial term {rho0} differs from (1 + u^2)^(-3/2)"),
                   ("path-memory-orbit-balances", "path-memory-low-memory"))


def prefactor_series():
    """(rho_0(u), rho_2(u), delta_u(u, beta)) of a = sqrt(1 + (m_a/m)(rho_0 + rho_2 eps^2))(1 + delta_u eps^2/u),
    read from the derivation's steps."""
    d = prefactor()
    rho = next(st.expr for st in d.steps if st.description.startswith("F_r/(m R Omega^2) = (m_a/m)"))
    du = next(st.expr for st in d.steps if st.description.startswith("the tangential balance u^2 = beta")).rhs
    return rho[0], rho[1], du


# --- the co-rotating linearisation and its short-memory limit ---------------------------------------

def rayleigh_reduction_model():
    """The Rayleigh reduction as a PlanarModel: (m + m_a) x'' = -kappa x + gamma_0 v (1 - |v|^2/V_0^2), with the
    coefficients of the low-memory expansion in the path-memory parameters (`rayleigh_reduction`)."""
    r = rayleigh_reduction()
    M = S.m + r["m_a"]
    sp2 = vx**2 + vy**2
    acc = tuple((-S.kappa * c + r["gamma_0"] * v * (1 - sp2 / r["V_0"] ** 2)) / M for c, v in ((x, vx), (y, vy)))
    return _cached_reduction(acc)


@lru_cache(maxsize=None)
def _cached_reduction(acc):
    from rayleigh_walker.theory.models.planar import PlanarModel
    return PlanarModel(name="path-memory-rayleigh", position=(x, y), velocity=(vx, vy), acceleration=acc,
                       parameters=dict(model().parameters), description="the Rayleigh reduction of the path memory",
                       units="SI: m, s, kg")


@lru_cache(maxsize=None)
def corotating_kernels():
    """(L_0, L_1, B_0(sigma), M_d(sigma)) of the path memory about the orbit (theory.steps.corotating), the integrands
    in the half-angle form (checked at 8 points each): the characteristic matrix is
    lambda^2 I - lambda L_1 - L_0 - integral B_0 w - integral M_d w e^{-lambda sigma}."""
    from rayleigh_walker.theory.steps.corotating import memory_matrices
    L0, L1, B0, B1, Md, w, _ = memory_matrices(model(), 1)
    if B1 != sp.zeros(2):
        raise RuntimeError("the path-memory integrand depends on the velocity")
    hB, hM = B0.applyfunc(half_angle), Md.applyfunc(half_angle)
    if not all(check_half_angle(a_, b_) for a_, b_ in zip(list(B0) + list(Md), list(hB) + list(hM))):
        raise RuntimeError("half-angle form of the co-rotating kernels does not match")
    return L0, L1, hB, hM


def sigma_taylor(e, order: int):
    """The Taylor polynomial of a co-rotating kernel e(sigma) to sigma^(order - 1), by polynomial algebra:
    sin and cos of the half angle h = Omega sigma/2 become symbols S, C, each Bessel function J_n(z) its power
    series (z is a multiple of S, so terms past S^(order + 2) cannot reach sigma^(order - 1) even after the
    1/S^3 of the kernels), C^2 = 1 - S^2 reduces the rational function, whose denominator is then free of S
    (checked), and S^i, C take the truncated series of sin h, cos h. Equal to sympy.series (a test compares),
    which reaches it through its general nseries machinery ten times slower on these kernels."""
    h = Omega * sigma / 2
    Ss, Cs = sp.symbols("S_h C_h")
    K = order // 2 + 3

    def J(n, z):
        n = int(n)
        return sum((-1) ** k * (z / 2) ** (2 * k + n) / (sp.factorial(k) * sp.factorial(k + n)) for k in range(K))
    e1 = e.subs({sp.cos(h): Cs, sp.sin(h): Ss}).replace(sp.besselj, J)
    if e1.has(sigma):
        raise ValueError(f"sigma_taylor: the kernel depends on sigma other than through sin, cos of {h}")
    num, den = sp.fraction(sp.cancel(sp.together(e1)))
    mod = sp.Poly(Cs**2 - 1 + Ss**2, Cs)
    num, den = sp.Poly(num, Cs).rem(mod), sp.Poly(den, Cs).rem(mod)
    if den.degree() > 0 or den.as_expr().has(Ss):
        raise ValueError(f"sigma_taylor: the denominator {den.as_expr()} still depends on the half angle")

    def trunc(x):
        x = sp.expand(x)
        return sum(x.coeff(sigma, k) * sigma**k for k in range(order))
    sin_s = trunc(sp.series(sp.sin(h), sigma, 0, order).removeO())
    cos_s = trunc(sp.series(sp.cos(h), sigma, 0, order).removeO())
    powers = [sp.Integer(1)]
    for _ in range(order - 1):                    # S^i starts at sigma^i: S^order and beyond do not contribute
        powers.append(trunc(powers[-1] * sin_s))
    total = 0
    for (j,), cj in zip(num.monoms(), num.coeffs()):
        part = sum(ci * powers[i] for (i,), ci in sp.Poly(cj, Ss).terms() if i < order)
        total += part * (cos_s if j == 1 else 1)
    return trunc(total / den.as_expr())


@lru_cache(maxsize=None)
def short_memory() -> Derived:
    """'path-memory-short-memory': the characteristic matrix, its kernels expanded in sigma and integrated
    exactly (integral sigma^p e^{-(lambda + 1/T_M) sigma} = p!/(lambda + 1/T_M)^(p+1)), expanded in T_M at fixed
    lambda: through T_M^3 it is the co-rotating matrix of the Rayleigh reduction (the pipeline on
    `rayleigh_reduction_model`), times (m + m_a)/m; at T_M^4 the two differ by the jerk term alone."""
    from rayleigh_walker.theory.steps import corotating
    lam = S.lam
    tr = Trace()
    L0, L1, B0, Md = corotating_kernels()
    tr.premise("the co-rotating linearisation of the path memory (corotating-characteristic): C(lambda) = lambda^2 I - "
               "lambda L_1 - L_0 - integral B_0 w - integral M_d w e^{-lambda sigma}", sp.Tuple(L0, L1, B0, Md))
    order = 4
    sB = tr.apply("series", f"B_0(sigma) and M_d(sigma) in powers of sigma, to sigma^{order - 1} (sigma_taylor: "
                  "the Bessel, sine and cosine series, C^2 = 1 - S^2)",
                  lambda _: sp.Tuple(B0.applyfunc(lambda e: sigma_taylor(e, order)),
                                     Md.applyfunc(lambda e: sigma_taylor(e, order))), None)
    sB0, sMd = sB
    IB = sB0.applyfunc(lambda e: sum(e.coeff(sigma, p) * sp.factorial(p) * T_M ** (p + 1) for p in range(order)))
    # p!/(lambda + 1/T_M)^(p+1) = p! T_M^(p+1) (1 + lambda T_M)^(-p-1), the binomial series to T_M^order
    K = sMd.applyfunc(lambda e: sum(e.coeff(sigma, p) * sp.factorial(p) * T_M ** (p + 1)
                                    * sum(sp.binomial(-p - 1, k) * (lam * T_M) ** k for k in range(order - p))
                                    for p in range(order)))
    C = lam**2 * sp.eye(2) - lam * L1 - L0 - IB - K
    tr.record("integrate", "term by term: integral sigma^p e^{-sigma/T_M} = p! T_M^(p+1), integral sigma^p "
              "e^{-(lambda + 1/T_M) sigma} = p!/(lambda + 1/T_M)^(p+1) = p! T_M^(p+1) sum_k binom(-p-1, k) "
              "(lambda T_M)^k, to T_M^4", C)
    dM = sp.Symbol("delta_M", positive=True)

    def in_T_M(e, top):
        e = sp.series(sp.together(e.subs(Me, dM * Me)), dM, 0, top + 1).removeO()
        return sp.expand(e)

    def poly_in_T_M(e, top):                    # C is a polynomial in T_M now: truncate it
        P = sp.Poly(sp.expand(e.subs(Me, dM * Me)), dM)   # raises if a negative power of T_M is left
        return sum(P.coeff_monomial(dM**k) * dM**k for k in range(top + 1))
    Cs = tr.apply("series", "in powers of T_M at fixed lambda, R, Omega (Me -> delta Me, to delta^4)",
                  lambda e: e.applyfunc(lambda c: poly_in_T_M(S.m * c, 4)), C)
    red = rayleigh_reduction_model()
    A0, _, _, _ = corotating.matrices(red, 1, closed=False)
    CR = lam**2 * sp.eye(2) - lam * A0[2:, 2:] - A0[2:, :2]
    MR = S.m + rayleigh_reduction()["m_a"]
    CRm = (MR * CR).applyfunc(lambda c: in_T_M(sp.simplify(c), 4))
    tr.record("substitute", "the Rayleigh reduction (m + m_a) x'' = -kappa x + gamma_0 v (1 - |v|^2/V_0^2) through the "
              "pipeline (theory.steps.corotating): (m + m_a)(lambda^2 I - lambda M_1 - M_0)", CRm)
    diff = (Cs - CRm).applyfunc(sp.expand)
    low = diff.applyfunc(lambda e: sp.expand(sum(e.coeff(dM, k) * dM**k for k in range(4))))
    through3 = all(is_zero(e) for e in low)
    c_j = low_memory_coefficients()["c_j"]
    J2 = sp.Matrix([[0, -1], [1, 0]])
    jerk = (-c_j * (lam * sp.eye(2) + Omega * J2) ** 3).applyfunc(sp.expand)
    at4 = diff.applyfunc(lambda e: e.coeff(dM, 4))
    is_jerk = all(is_zero(a_ - b_) for a_, b_ in zip(at4, jerk))
    tr.record("compare", f"m C(lambda) - (m + m_a) C_R(lambda): zero through T_M^3: {through3}; at T_M^4 it is "
              f"-c_j (lambda I + Omega J)^3, the linearised jerk force c_j x''': {is_jerk}", at4)
    agrees = through3 and is_jerk
    eq = sp.Eq(S.m * sp.Symbol("C(lambda)"), MR * sp.Symbol("C_R(lambda)") - c_j * sp.Symbol("(lambda I + Omega J)^3"),
               evaluate=False)
    return tr.done("path-memory-short-memory", "Sec. III D: the short-memory limit of the path-memory linearisation "
                   "against the Rayleigh reduction", eq,
                   Comparison(sp.Eq(sp.Symbol("C_R(lambda)"), CR), agrees,
                              "through T_M^3 the path-memory characteristic matrix is the Rayleigh reduction's times "
                              "(m + m_a)/m, and the first difference is the jerk term at T_M^4 (relative size "
                              "Omega T_M)" if agrees else "the short-memory limit differs from the Rayleigh reduction"),
                   ("corotating-characteristic", "path-memory-low-memory"))


def derive() -> dict[str, Derived]:
    """Every derived result of the path memory, by label (the registry's 'path-memory')."""
    from rayleigh_walker.theory.steps import corotating
    co = [Derived(f"path-memory-{d.label}", d.paper, d.equation, d.steps, d.comparison, d.premises)
          for d in corotating.derive(model(), 1).values()]
    out = [force(), groups(), free_speed(), walking_threshold(), *low_memory().values(), orbit_balances(),
           prefactor(), *co, short_memory(), *straight_walking().values(), rotating_low_memory()]
    return {d.label: d for d in out}


# --- calibration to the paper's drop ------------------------------------------------------------

V_cal, T_V_cal = sp.Symbol("V_0", positive=True), sp.Symbol("T_V", positive=True)


@lru_cache(maxsize=None)
def calibration():
    """{D: ..., A: ...} such that the exact free speed is V_0 and T_V = m/gamma_0 (gamma_0 of the low-memory
    expansion, the paper's definition T_V = m/gamma_0), for given m, k_F, T_F, Me, g (SymPy solve)."""
    _, _, u2 = _free_trace()
    u0 = S.k_F * T_M * V_cal
    probe = {S.k_F: 1, S.T_F: 1, Me: 1, V_cal: sp.Rational(3, 2)}

    def solves(b_):                                # squaring made a spurious root: keep the ones that solve it
        return abs(complex(sp.N((u2.subs(beta, b_) - u0**2).subs(probe)))) < 1e-12
    betas = [b_ for b_ in sp.solve(sp.Eq(u2, u0**2), beta) if solves(b_)]
    if len(betas) != 1:
        raise RuntimeError(f"calibration: beta(u) not unique: {betas}")
    gamma_w = low_memory_coefficients()["gamma_w"]
    sol = sp.solve([sp.Eq(T_V_cal * (gamma_w - D), S.m), sp.Eq(group_values()[beta], betas[0])], [D, A], dict=True)
    if len(sol) != 1:
        raise RuntimeError(f"calibration: no unique (D, A): {sol}")
    return {D: sp.simplify(sol[0][D]), A: sp.simplify(sol[0][A]), beta: betas[0]}


# --- generated code: the recipe (theory.paper_code runs it through the cache) ------------------------------

def functions_recipe() -> dict:
    """What to generate for the numbers of the path-memory model (theory.paper_code.pathmemory names the
    callables), numpy back end with scipy's Bessel functions; parameters in the order of PARAMS (m, D, A, k_F, T_F,
    Me, kappa, g). The orbits, their stability and the trajectories are those of any memory model, from the
    built-in model's own generated code (theory.compiled), not from here.

    groups(*p) -> (kappa_M, beta, chi); free_u(beta) -> u; threshold(*p) -> Me_W;
    calibration(m, k_F, T_F, Me, V_0, T_V, g) -> (D, A); reduction(*p) -> (gamma_0, V_0, m_a, T_V, omega_M);
    prefactor(u, beta) -> (rho_0, rho_2, delta_u)."""
    P = PARAMS
    gv = group_values()
    cal = calibration()
    red = rayleigh_reduction()
    rho0, rho2, du = prefactor_series()
    np_ = ["numpy", "scipy"]
    fns = [
        (P, [gv[kappa_M], gv[beta], gv[chi]], np_, False),
        ((beta,), sp.sqrt(2 * beta - 1 - sp.sqrt(1 + 4 * beta)) / sp.sqrt(2), np_, False),
        (P, walking_threshold().equation.rhs, np_, False),
        ((S.m, S.k_F, S.T_F, Me, V_cal, T_V_cal, g), [cal[D], cal[A]], np_, False),
        (P, [red["gamma_0"], red["V_0"], red["m_a"], red["T_V"], red["omega_M"]], np_, False),
        ((u, beta), [rho0, rho2, du], np_, True),
    ]
    defaults = {str(k): float(v) for k, v in model().parameters.items()}
    return {"functions": fns, "payload": {"defaults": defaults}}


# --- the rotating bath in the low-memory limit -------------------------------------------------------------

Omega_b = sp.Symbol("Omega_b", positive=True)       # the bath's angular velocity (counter-clockwise)


@lru_cache(maxsize=None)
def rotating_low_memory() -> Derived:
    """'path-memory-rotating-low-memory': on a bath rotating at Omega_b, the orbit of the low-memory reduction has
    radius r = (1 + m_a/m) V/(2 Omega_b): over the inertial radius V/(2 Omega_b), the ratio 1 + m_a/m.

    Premises: the low-memory force of the path memory (path-memory-low-memory: gamma_0 v (1 - |v|^2/V_0^2)
    - m_a a, the added mass m_a from the T_M expansion) and the Coriolis force -2 m Omega_b z x v, which acts on
    the drop's mass alone (the wave's added mass is not a body in the rotating frame). On a circle of radius r at
    speed V (clockwise for Omega_b > 0) the radial balance is -m V^2/r = m_a V^2/r - 2 m Omega_b V, so
    r 2 Omega_b/V = 1 + m_a/m with V the orbit's speed; the tangential balance makes V = V_0 only where the jerk
    term c_j j = -c_j Omega^2 v of the expansion is negligible (it slows a curved path)."""
    c = low_memory_coefficients()
    r, V = sp.Symbol("r", positive=True), sp.Symbol("V", positive=True)
    tr = Trace()
    tr.premise("low-memory force -m_a a (path-memory-low-memory) and the Coriolis force -2 m Omega_b z x v on the "
               "drop: the radial balance of a circle (r, V) in the bath's frame", sp.Eq(-S.m * V**2 / r,
                                                                                      c["m_a"] * V**2 / r
                                                                                      - 2 * S.m * Omega_b * V))
    (r_sol,) = sp.solve(sp.Eq(-S.m * V**2 / r, c["m_a"] * V**2 / r - 2 * S.m * Omega_b * V), r)
    tr.record("solve", "for r", r_sol)
    ratio = sp.simplify(r_sol / (V / (2 * Omega_b)))
    tr.record("simplify", "over the inertial radius V/(2 Omega_b) of the orbit's speed V", ratio)
    if sp.simplify(ratio - (1 + c["m_a"] / S.m)) != 0:
        raise RuntimeError(f"the low-memory radius ratio is not 1 + m_a/m: {ratio}")
    # where the drop starts to walk (beta = 2, walking threshold), with A eliminated by the threshold
    A_w = sp.solve(sp.Eq(group_values()[beta], 2), A)
    if len(A_w) != 1:
        raise RuntimeError(f"beta = 2 does not fix A uniquely: {A_w}")
    at_threshold = sp.simplify(ratio.subs(A, A_w[0]))
    tr.record("substitute", "at the walking threshold beta = 2 (A from it): the ratio there", at_threshold)
    return tr.done("path-memory-rotating-low-memory",
                   "beyond the paper: the orbital radius on a rotating bath over u_0/(2 Omega) in the low-memory "
                   "limit (Fort et al. 2010; Bush, Oza & Molacek 2014: a boost of about 1.2-1.3)",
                   sp.Eq(sp.Symbol("r") * 2 * Omega_b / sp.Symbol("V"), 1 + c["m_a"] / S.m), None,
                   premises=("path-memory-low-memory",))


def rotating_low_memory_at_threshold():
    """1 + m_a/m at the walking threshold beta = 2, as derived in rotating_low_memory's last step."""
    return rotating_low_memory().steps[-1].expr


# --- straight walking (Oza, Rosales & Bush 2013, Sec. 5) ----------------------------------------------------

lam_s = sp.Symbol("lambda")
V_s = sp.Symbol("V", positive=True)


@lru_cache(maxsize=None)
def straight_walking() -> dict[str, Derived]:
    """'path-memory-straight-inline' and 'path-memory-straight-lateral': the characteristic functions of the free
    walking state x = (V t, 0) without a well, in closed form.

    Linearised about the straight path, d = x - x(t - sigma) = (V sigma, 0) + (delta(t) - delta(t - sigma)), the
    memory force's Jacobian db/dd at (V sigma, 0) is diagonal: k_in(sigma) along the path, k_lat(sigma) across it
    (SymPy's Jacobian of the derived b). A perturbation e^{lambda t} gives
    F(lambda) = m lambda^2 + D lambda - m integral k(sigma) (1 - e^{-lambda sigma}) e^{-sigma/T_M} d sigma,
    and the integrals are Laplace transforms at z = 1/T_M and 1/T_M + lambda (sympy.laplace_transform), analytic for
    Re lambda > -1/T_M. lambda = 0 is a zero of both (a translation); the lateral one is a double zero (a turn of
    the walking direction), by the free-walking balance D V = m integral b_x e^{-sigma/T_M}."""
    b = memory_kernel()
    dx, dy = sp.symbols("delta_x delta_y", real=True)
    z = sp.Symbol("z", positive=True)
    tr = Trace()
    bd = tr.apply("substitute", "b in the chord d = x - x(t - sigma) (b depends on it alone)",
                  lambda e: e.subs({x: xs + dx, y: ys + dy}), b)
    if bd.free_symbols & {x, y, xs, ys}:
        raise RuntimeError("the memory integrand depends on more than the chord")
    J = tr.apply("differentiate", "the Jacobian db/dd at the straight path d = (V sigma, 0)",
                 lambda e: e.jacobian([dx, dy]).subs({dy: 0}).subs({dx: V_s * sigma}).applyfunc(sp.simplify), bd)
    if J[0, 1] != 0 or J[1, 0] != 0:
        raise RuntimeError(f"the Jacobian of the straight path is not diagonal: {J}")
    # the free-walking balance, to check the lateral double zero
    bx = sp.simplify(bd[0].subs({dy: 0}).subs({dx: V_s * sigma}))
    free = sp.simplify(sp.laplace_transform(bx, sigma, z, noconds=True).subs(z, 1 / T_M))
    out = {}
    for label, k, what in (("path-memory-straight-inline", J[0, 0], "along the path"),
                           ("path-memory-straight-lateral", J[1, 1], "across the path")):
        t2 = Trace(list(tr.steps))
        k = sp.expand(k)
        Lk = sp.simplify(sp.laplace_transform(k, sigma, z, noconds=True))
        t2.record("integrate", f"Laplace transform of k {what}: integral k e^{{-z sigma}} d sigma", Lk)
        F = sp.expand(S.m * lam_s**2 + D * lam_s - S.m * (Lk.subs(z, 1 / T_M) - Lk.subs(z, 1 / T_M + lam_s)))
        t2.record("identify", "F(lambda) = m lambda^2 + D lambda - m (L k(1/T_M) - L k(1/T_M + lambda))", F)
        at0 = sp.simplify(F.subs(lam_s, 0))
        slope = sp.simplify(sp.diff(F, lam_s).subs(lam_s, 0))
        if at0 != 0:
            raise RuntimeError(f"lambda = 0 is not a zero of {label}: {at0}")
        t2.record("check", "F(0) = 0: the translation", at0)
        if label.endswith("lateral"):
            # F'(0) = D - (m/V) integral b_x e^{-sigma/T_M}: zero on the free-walking balance D V = m integral ...
            on_balance = sp.simplify(slope.subs(D, S.m * free / V_s))
            if on_balance != 0:
                raise RuntimeError(f"the lateral zero at lambda = 0 is not double: F'(0) = {on_balance}")
            t2.record("check", "F'(0) = 0 on the free-walking balance D V = m integral b_x e^{-sigma/T_M}: a double "
                      "zero (the turn of the walking direction)", on_balance)
        else:
            t2.record("identify", "F'(0), in general not zero: a simple zero", slope)
        out[label] = t2.done(label, f"beyond the paper: Oza, Rosales & Bush (2013) Sec. 5, the walking state's "
                             f"perturbations {what}", sp.Eq(sp.Function("F")(lam_s), F), None,
                             premises=("path-memory-force",))
    return out


def straight_walking_recipe() -> dict:
    """(lambda, V, *PARAMS) -> (F_in, F_lat), numpy complex (the closed forms of straight_walking)."""
    d = straight_walking()
    exprs = [d["path-memory-straight-inline"].equation.rhs, d["path-memory-straight-lateral"].equation.rhs]
    return {"functions": [((lam_s, V_s) + PARAMS, exprs, ["numpy", "scipy"], True)]}
