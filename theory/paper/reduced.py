"""Beyond the paper: the Gamma -> oo reduced dynamics of the paper's model (its large-amplitude tones).

Gamma -> oo slaves the speed to 1: z' = e^{i th}, th' = x sin th - y cos th = L. Then L e^{-r^2/2} = K is
conserved, r'^2 + K^2 e^{r^2}/r^2 = 1, so r oscillates in the effective potential U_K = K^2 e^{r^2}/r^2
(minimum at r = 1 for every K) with period T = 2 int_{r-}^{r+} dr/sqrt(1 - U_K); Omega_r = 2 pi/T -> sqrt 2
as the amplitude -> 0, with the amplitude correction derived by Lindstedt-Poincare. The orbit's
x(t) = r cos phi has tones <phi'> + n Omega_r. Specific to the Rayleigh model (models.rayleigh).
"""
from __future__ import annotations

import math
from functools import lru_cache

import mpmath
import sympy as sp
from sympy.simplify.fu import TR8

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Comparison, Derived, Trace
from rayleigh_walker.theory.paper.dimensionless import derive as derive_model, x, y
from rayleigh_walker.theory.steps.roots import asymptotics
from rayleigh_walker.theory.machinery.trig import reduce_sin_powers

G, tau = S.Gamma, S.tau
th = sp.Function("theta")
r_sym = sp.Symbol("r", positive=True)
K_sym = sp.Symbol("K", positive=True)
A_sym = sp.Symbol("A", positive=True)


def _model():
    """The paper's model (the built-in 'rayleigh' is this object)."""
    from rayleigh_walker.theory.paper.dimensionless import planar_model
    return planar_model()


def _taylor(expr, var, n):
    """Taylor polynomial of expr about var = 0 to degree n (derivatives, no series machinery)."""
    out, d = sp.Integer(0), expr
    for k in range(n + 1):
        out += sp.expand(d.subs(var, 0)) / math.factorial(k) * var**k
        d = sp.diff(d, var)
    return sp.expand(out)


@lru_cache(maxsize=None)
def reduced_dynamics():
    """Symbolic facts of the reduced dynamics; returns (trace, dict of results)."""
    tr = Trace()
    t = tau
    v = sp.Function("v")
    V_, TH_ = sp.symbols("v theta_t")
    # 1. the limit Gamma -> oo: z' = v e^{i th}; project Eq. (3) on the velocity and the normal
    eq3 = derive_model()["rayleigh-dimensionless"].equation
    tr.premise("Eq. (3)", eq3)
    sub = {x(t).diff(t): v(t) * sp.cos(th(t)), y(t).diff(t): v(t) * sp.sin(th(t))}
    acc = [sp.diff(v(t) * sp.cos(th(t)), t), sp.diff(v(t) * sp.sin(th(t)), t)]
    resid = [acc[i] - eq3.rhs[i].subs(sub) for i in range(2)]
    tang = reduce_sin_powers(resid[0] * sp.cos(th(t)) + resid[1] * sp.sin(th(t)), th(t))
    norm = reduce_sin_powers(-resid[0] * sp.sin(th(t)) + resid[1] * sp.cos(th(t)), th(t))
    tr.record("project", "x' = v cos th, y' = v sin th in Eq. (3); tangential and normal components", sp.Tuple(
        sp.Eq(tang, 0), sp.Eq(norm, 0)))
    jet = {v(t).diff(t): V_, th(t).diff(t): TH_}
    vdot = sp.solve(tang.subs(jet), V_)[0]
    thdot = sp.solve(norm.subs(jet), TH_)[0]
    tr.record("identify", "v' = -(x cos th + y sin th) + Gamma v (1 - v^2): v -> 1 (slaved) as Gamma -> oo; "
              "then th' =", sp.Tuple(sp.Eq(v(t).diff(t), vdot), sp.Eq(th(t).diff(t), thdot)))
    X_, Y_, T_ = sp.symbols("x y theta", real=True)
    red = thdot.subs(v(t), 1).subs({x(t): X_, y(t): Y_, th(t): T_})
    flow = {X_: sp.cos(T_), Y_: sp.sin(T_), T_: X_ * sp.sin(T_) - Y_ * sp.cos(T_)}
    if sp.expand(red - flow[T_]) != 0:
        raise RuntimeError(f"reduced th' = {red}")

    def ddt(e):
        return sp.expand(sum(sp.diff(e, q) * fq for q, fq in flow.items()))

    L = X_ * sp.sin(T_) - Y_ * sp.cos(T_)
    r2 = X_**2 + Y_**2
    # 2. invariant
    dL = sp.factor(ddt(L))
    tr.record("differentiate", "L = x sin th - y cos th (= th' = angular momentum, |v| = 1): dL/dt", dL)
    dr2 = ddt(r2 / 2)
    tr.record("differentiate", "d(r^2/2)/dt = x cos th + y sin th, so dL/dt = L d(r^2/2)/dt", dr2)
    inv = L * sp.exp(-r2 / 2)
    d_inv = reduce_sin_powers(sp.expand(ddt(inv) * sp.exp(r2 / 2)), T_)
    tr.record("check", "e^{r^2/2} d/dt [L e^{-r^2/2}] along the flow", d_inv)
    if d_inv != 0:
        raise RuntimeError("L e^{-r^2/2} is not conserved")
    # 3. radial equation: (r r')^2 + L^2 = r^2 |v|^2
    ident = reduce_sin_powers(dr2**2 + L**2 - r2, T_)     # r r' = x cos th + y sin th
    tr.record("check", "(r r')^2 + L^2 - r^2 (Lagrange identity with |v| = 1)", ident)
    if ident != 0:
        raise RuntimeError("radial identity fails")
    U = K_sym**2 * sp.exp(r_sym**2) / r_sym**2
    energy = sp.Eq(sp.Symbol("r'") ** 2 + U, 1)
    tr.record("substitute", "L = K e^{r^2/2}: r'^2 = 1 - L^2/r^2", energy)
    tr_inv = Trace(list(tr.steps))
    tr.record("identify", "T(K) = 2 int_{r-}^{r+} dr/sqrt(1 - K^2 e^{r^2}/r^2), r+- roots of r e^{-r^2/2} = K "
              "(K < e^{-1/2})", sp.Eq(sp.Symbol("T"), 2 * sp.Integral(1 / sp.sqrt(1 - U), (r_sym, sp.Symbol("r_-"),
                                                                                     sp.Symbol("r_+")))))
    # 4. effective potential and small oscillations
    crit = sp.solve(sp.cancel(sp.diff(U, r_sym) / U), r_sym)
    tr.record("solve", "U_K'(r) = 0 (minimum of the effective potential, every K)", sp.Tuple(*crit))
    if crit != [1]:
        raise RuntimeError(f"U_K' = 0 at {crit}")
    omega0_sq = sp.expand(sp.diff(U, r_sym, 2).subs(r_sym, 1) / 2)
    tr.record("linearise", "r'' = -U_K'(r)/2 (differentiate the energy); Omega_0^2 = U_K''(1)/2", omega0_sq)
    K_circle = sp.exp(-sp.Rational(1, 2))
    omega0 = sp.sqrt(omega0_sq.subs(K_sym, K_circle))
    tr.record("substitute", "circle r = 1: L = 1, K = e^{-1/2}; Omega_0 =", omega0)
    large = asymptotics(_model())["large"]["slow+"]
    w_inf = sp.limit(sp.im(large), G, sp.oo)
    tr.record("compare", f"Omega_0 = lim_(Gamma -> oo) Im lambda_+ (floquet) = {sp.sstr(w_inf)}: "
              f"{sp.simplify(omega0 - w_inf) == 0}", w_inf)
    # 5. Lindstedt-Poincare
    lp = lindstedt()
    tr.record("series", "Lindstedt-Poincare for r = 1 + rho, rho'' = -u'(1 + rho)/2, u = e^{r^2-1}/r^2 "
              "(K^2 e scaled out: Omega = sqrt(K^2 e) Omega~), a = first-harmonic amplitude: Omega~(a) =",
              lp["Omega_tilde"])
    tr.record("series", "r+ = 1 + A: K^2 e = (1 + A)^2 e^{1 - (1+A)^2}, a(A) from rho(0) = A: Omega_r(A) =",
              lp["Omega_A"])
    tr.record("series", "mean angular velocity <phi'> = K <e^{r^2/2}/r^2> over one radial period", lp["phidot_A"])
    tr.record("series", "tones of x(t) normalised by the fundamental f_0 = <phi'>: 1 + n Omega_r/<phi'>, with "
              "Omega_r/<phi'> =", lp["ratio_A"])
    num = reduced_orbit(0.05)
    err = abs(float(num["Omega_r"]) - float(lp["Omega_A"].subs(A_sym, sp.Rational(1, 20))))
    tr.record("check", f"exact integral (mpmath quad) at A = 0.05: Omega_r = {float(num['Omega_r']):.10f}, "
              f"series error {err:.1e} (O(A^3))", sp.Float(err, 3))
    if err > 1e-3:
        raise RuntimeError(f"Lindstedt series misses the exact period integral by {err}")
    return tr_inv, tr, {"invariant": inv, "K": K_sym, "U": U, "energy": energy, "omega0": omega0,
                        "omega0_sq_K": omega0_sq, **lp}


@lru_cache(maxsize=None)
def lindstedt():
    """Lindstedt-Poincare for rho'' = -u'(1 + rho)/2, u = e^{r^2 - 1}/r^2, to a^2 in the frequency.

    Returns Omega~(a), rho(T) (T = Omega t), a(A) with r+ = 1 + A, and Omega_r(A), <phi'>(A) and
    their ratio to O(A^2) (the O(A^3) terms are not computed).
    """
    a, T = sp.symbols("a T")
    rho_s = sp.Symbol("rho")
    u = sp.exp((1 + rho_s) ** 2 - 1) / (1 + rho_s) ** 2
    force = _taylor(-sp.diff(u, rho_s) / 2, rho_s, 3)          # -2 rho + g2 rho^2 + g3 rho^3
    om0 = sp.sqrt(-force.coeff(rho_s, 1))
    W1, W2 = sp.symbols("W1 W2")
    Om = om0 * (1 + W1 * a + W2 * a**2)
    c2 = sp.symbols("c2_0:3")
    c3 = sp.symbols("c3_0:4")
    rho = a * sp.cos(T) + a**2 * sum(c * sp.cos(j * T) for j, c in enumerate(c2)) \
        + a**3 * sum(c * sp.cos(j * T) for j, c in enumerate(c3))
    res = sp.expand(Om**2 * sp.diff(rho, T, 2) - force.subs(rho_s, rho))
    sols = {}
    for k, unk, norm in ((2, (W1,) + c2, c2[1]), (3, (W2,) + c3, c3[1])):
        ck = sp.expand(TR8(sp.expand(res.coeff(a, k).subs(sols))))
        eqs = [sp.expand(ck.as_independent(T)[0])] + [sp.expand(ck.coeff(sp.cos(j * T))) for j in range(1, 5)]
        if sp.expand(ck - eqs[0] - sum(e * sp.cos(j * T) for j, e in enumerate(eqs) if j)) != 0:
            raise RuntimeError(f"Lindstedt order a^{k}: not a cosine polynomial: {ck}")
        # normalisation: the cos T part of rho_k is zero (a is the first-harmonic amplitude)
        (s,) = sp.linsolve([e for e in eqs if e != 0] + [norm], unk)
        sols.update(dict(zip(unk, s)))
    Om_tilde = sp.expand(Om.subs(sols))
    rho_sol = sp.expand(rho.subs(sols))
    A = A_sym
    # r+ = 1 + A = 1 + rho(T = 0): invert to a(A) = A + b1 A^2
    rho_max = sp.expand(rho_sol.subs(T, 0))
    b1 = sp.Symbol("b1")
    b1v = sp.solve(sp.expand(rho_max.subs(a, A + b1 * A**2)).coeff(A, 2), b1)[0]
    a_of_A = A + b1v * A**2
    kappa = (1 + A) ** 2 * sp.exp(1 - (1 + A) ** 2)                  # K^2 e at r+ = 1 + A
    Om_A = _taylor(sp.sqrt(_taylor(kappa, A, 3)) * Om_tilde.subs(a, a_of_A), A, 2)
    # mean angular velocity: phi' = K e^{r^2/2}/r^2 = sqrt(kappa) h(rho), h = e^{rho + rho^2/2}/(1 + rho)^2
    h = _taylor(sp.exp(rho_s + rho_s**2 / 2) / (1 + rho_s) ** 2, rho_s, 2)
    h_t = sp.expand(h.subs(rho_s, rho_sol))
    h_t = sum(h_t.coeff(a, k) * a**k for k in range(3))
    h_mean = sp.expand(TR8(h_t)).as_independent(T)[0]               # average over T in [0, 2 pi)
    phid_A = _taylor(sp.sqrt(_taylor(kappa, A, 3)) * h_mean.subs(a, a_of_A), A, 2)
    ratio_A = _taylor(Om_A / phid_A, A, 2)
    return {"Omega_tilde": Om_tilde, "rho": rho_sol, "a_of_A": a_of_A, "Omega_A": Om_A,
            "phidot_A": phid_A, "ratio_A": ratio_A, "force": force}


# --- numerics of the exact period integral ---------------------------------------------------------

def _turning_points(A, dps):
    with mpmath.workdps(dps):
        rp = 1 + mpmath.mpf(A)
        K = rp * mpmath.exp(-rp**2 / 2)
        f = lambda r: mpmath.log(r) - r**2 / 2 - mpmath.log(K)
        rm = mpmath.findroot(f, (K, mpmath.mpf(1)), solver="anderson")
        return K, rm, rp


def reduced_orbit(A, dps: int = 30):
    """The radial oscillation of the reduced dynamics with r+ = 1 + A (A > 0), from the exact integrals.

    T = 2 int dr/sqrt(1 - U), r = c + h sin(phi) (c, h = mid-point and half-width): dr = h cos(phi)
    dphi removes the inverse-square-root endpoint singularities; 1 - U = -expm1(g) with g written
    about the nearer turning point (K = r+- e^{-r+-^2/2}), so no cancellation near the endpoints.
    Returns dict(K, r_minus, r_plus, T, Omega_r, mean_phidot, ratio = Omega_r/<phi'>).
    """
    A = float(A)
    if not A > 0:
        raise ValueError(f"A={A}: the radial amplitude must be positive")
    with mpmath.workdps(dps):
        K, rm, rp = _turning_points(A, dps)
        h = (rp - rm) / 2

        def one_minus_U(ph):
            if ph >= 0:   # near r+
                d = -h * 2 * mpmath.sin(mpmath.pi / 4 - ph / 2) ** 2        # r - r+
                r = rp + d
                g = d * (r + rp) - 2 * mpmath.log1p(d / rp)
            else:          # near r-
                d = h * 2 * mpmath.sin(mpmath.pi / 4 + ph / 2) ** 2         # r - r-
                r = rm + d
                g = d * (r + rm) - 2 * mpmath.log1p(d / rm)
            return r, -mpmath.expm1(g)

        def dt(ph):
            r, q = one_minus_U(ph)
            return h * mpmath.cos(ph) / mpmath.sqrt(q)

        def dphi(ph):
            r, q = one_minus_U(ph)
            return K * mpmath.exp(r**2 / 2) / r**2 * h * mpmath.cos(ph) / mpmath.sqrt(q)

        lims = [-mpmath.pi / 2, 0, mpmath.pi / 2]
        T = 2 * mpmath.quad(dt, lims)
        Phi = 2 * mpmath.quad(dphi, lims)
        Om = 2 * mpmath.pi / T
        mean = Phi / T
        return {"K": K, "r_minus": rm, "r_plus": rp, "T": T, "Omega_r": Om, "mean_phidot": mean,
                "ratio": Om / mean}


def reduced_frequency(A, dps: int = 30) -> float:
    """Radial angular frequency Omega_r(A) = 2 pi/T of the Gamma -> oo reduced dynamics, r+ = 1 + A."""
    return float(reduced_orbit(A, dps)["Omega_r"])


@lru_cache(maxsize=None)
def derive() -> dict[str, Derived]:
    """'reduced-dynamics-invariant' and 'reduced-radial-frequency' (Gamma -> oo)."""
    out = {}
    tr_inv, tr_om, red = reduced_dynamics()
    d_inv = tr_inv.done("reduced-dynamics-invariant",
                        "beyond the paper: Gamma -> oo, x' = cos th, y' = sin th, th' = x sin th - y cos th",
                        sp.Eq(red["invariant"], K_sym), premises=("rayleigh-dimensionless",))
    out[d_inv.label] = d_inv
    Om = sp.Symbol("Omega_r")
    om_0 = red["Omega_A"].subs(A_sym, 0)
    paper_om = sp.sqrt(2)                            # the paper's 2 pi f_1^+ - 1 = sqrt 2
    w_inf = sp.limit(sp.im(asymptotics(_model())["large"]["slow+"]), G, sp.oo)
    ok = sp.simplify(om_0 - paper_om) == 0 and sp.simplify(om_0 - w_inf) == 0
    d_om = tr_om.done("reduced-radial-frequency",
                      "beyond the paper: radial frequency of the reduced dynamics, r+ = 1 + A; "
                      "Sec. III D 2 pi f_1^+ = 1 + sqrt 2", sp.Eq(Om, red["Omega_A"]),
                      Comparison(sp.Eq(Om, paper_om), ok,
                                 f"A -> 0: Omega_r = {sp.sstr(om_0)}; the paper's 2 pi f_1^+ - 1 = sqrt 2; "
                                 f"lim Im lambda_+ of floquet = {sp.sstr(w_inf)}; finite A: Omega_r = "
                                 f"{sp.sstr(sp.factor(red['Omega_A']))}"),
                      ("reduced-dynamics-invariant", "floquet-asymptotic"))
    out[d_om.label] = d_om
    return out


def reduced_peaks(A, n_max: int = 3):
    """Where the tones <phi'> + n Omega_r of a reduced (Gamma -> oo) orbit of amplitude A sit.

    'by_f0': normalised by the fundamental f_0 = <phi'> of that orbit (the paper's f/f_0);
    'by_orbit': in units of the final circular orbit's frequency (1).
    """
    o = reduced_orbit(A)
    om, ph = float(o["Omega_r"]), float(o["mean_phidot"])
    return {"Omega_r": om, "mean_phidot": ph,
            "by_f0": {n: 1 + n * om / ph for n in range(n_max + 1)},
            "by_orbit": {n: ph + n * om for n in range(n_max + 1)}}
