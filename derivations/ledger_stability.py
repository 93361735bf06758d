"""Ledger entries of the linear stability of the circular orbit (Sec. III D, Fig. 6(c,d))."""
from __future__ import annotations

import numpy as np
import scipy.optimize
import sympy as sp
from scipy.integrate import solve_ivp

from rayleigh_walker.numerics import monodromy as mono
from rayleigh_walker.numerics import ode
from rayleigh_walker.theory import floquet, linearization, model
from rayleigh_walker.theory.derived import show

from .claims import Check, Outcome, claim, relative

GAMMA_EXP = 25.5          # the paper's experimental Gamma (Fig. 2(b), 6)


def jacobian_error(Gamma=3.0, n=16, step=1e-6) -> float:
    """Max |A(t) - finite-difference Jacobian of Eq. (3)'s right-hand side along the orbit|."""
    f = model.rhs_dimensionless()
    A = linearization.lambdified_matrix()
    worst = 0.0
    for t in np.linspace(0, np.pi, n, endpoint=False):
        z0 = np.array([np.cos(t), -np.sin(t), np.sin(t), np.cos(t)])
        J = np.empty((4, 4))
        for j in range(4):
            e = np.zeros(4)
            e[j] = step
            J[:, j] = (np.array(f(*(z0 + e), Gamma), float) - np.array(f(*(z0 - e), Gamma), float)) / (2 * step)
        worst = max(worst, float(np.max(np.abs(J - A(t, Gamma)))))
    return worst


def linear_vs_nonlinear(Gamma=2.0, eps=1e-6, t_max=10.0) -> float:
    """(nonlinear - orbit)/eps against the solution of Z' = A Z: max difference over [0, t_max]."""
    A = linearization.lambdified_matrix()
    z1 = np.array([0.3, -0.2, 0.1, 0.5])
    orbit = lambda t: np.array([np.cos(t), -np.sin(t), np.sin(t), np.cos(t)])
    nl = ode.integrate(Gamma, orbit(0) + eps * z1, t_max, rtol=1e-13, atol=1e-15)
    lin = solve_ivp(lambda t, z: A(t, Gamma) @ z, (0, t_max), z1, method="DOP853", rtol=1e-12, atol=1e-14,
                    dense_output=True)
    t = np.linspace(0, t_max, 200)
    diff = (nl.sol(t) - orbit(t)) / eps - lin.sol(t)
    return float(np.max(np.abs(diff)))


@claim("linearized-equations", "Eq. (5)", "x_1'' + Gamma x_1' + x_1 = Gamma(y_1' sin 2t + x_1' cos 2t), "
       "y_1'' + Gamma y_1' + y_1 = Gamma(x_1' sin 2t - y_1' cos 2t)")
def _linearized():
    d = linearization.derive()
    ok = d["linearized-x"].comparison.agrees and d["linearized-y"].comparison.agrees
    reason = ("derived by the eps-expansion of Eq. (3): " + "; ".join(show(d[k].equation) for k in
              ("linearized-x", "linearized-y")) + f" ({'identical to' if ok else 'differs from'} the printed Eq. (5))")
    return Outcome(None, "reproduced" if ok else "not reproduced", reason,
                   Check("(nonlinear - orbit)/eps against the linear solution, eps = 1e-6, Gamma = 2 (max abs.)",
                         linear_vs_nonlinear(), 1e-4))


@claim("floquet-matrix", "Eq. (6)", "A(t) with state (x_1, x_1', y_1, y_1'), pi-periodic")
def _matrix():
    d = linearization.derive()["floquet-matrix"]
    ok = d.comparison.agrees
    return Outcome(None, "reproduced" if ok else "not reproduced",
                   f"derived A(t) is {d.comparison.detail} with the printed matrix; A(t + pi) = A(t) shown symbolically",
                   Check("A(t) against a central-difference Jacobian of Eq. (3) along the orbit (max abs.)",
                         jacobian_error(), 1e-6))


def _monodromy_error(gamma, mode, part):
    r = mono.monodromy(gamma)
    e = mono.relative_errors(r)[mode]
    return e[0] if part == "re" else e[1]


@claim("floquet-fs", "Sec. III D, Eq. for 2 pi f_s; Fig. 6 caption", "2 pi f_s = 1 + 2 Gamma i, i.e. mu_s ~ -2 Gamma + i; "
       "value of Re mu_s at Gamma = 25.5", paper_value=-2 * GAMMA_EXP)
def _fs():
    ex = mono.exact(GAMMA_EXP)["fast"]
    asym = floquet.asymptotics()["large"]["fast"]
    rel = relative(ex.real, -2 * GAMMA_EXP)
    ok = sp.limit(asym / (-2 * floquet.G), floquet.G, sp.oo) == 1 and rel < 0.01
    reason = (f"exact Re mu_s = {ex.real:.6f} at Gamma = 25.5 ({rel:.1e} from -2 Gamma); Im mu_s = {ex.imag:g} exactly; "
              f"derived expansion lambda_s = {sp.sstr(asym)}: the paper keeps the leading term")
    return Outcome(ex.real, "reproduced" if ok else "not reproduced", reason,
                   Check("monodromy Re mu_s against the exact root at Gamma = 25.5 (rel.)",
                         _monodromy_error(GAMMA_EXP, "fast", "re"), 1e-8))


@claim("floquet-f0", "Sec. III D, 2 pi f_0 = 1", "a neutral exponent mu_0 = i (rotation invariance)", paper_value=1.0)
def _f0():
    nm = floquet.neutral_mode()
    ex = mono.exact(GAMMA_EXP)["neutral"]
    r = mono.monodromy(GAMMA_EXP)
    ok = nm["solves"] and nm["multiplier"] == -1
    reason = (f"lambda = 0 is a root of the characteristic polynomial for every Gamma: mu_0 = i, multiplier -1; its "
              f"mode (x_1, y_1) = {nm['mode']} is d/dpsi of the orbit (a phase shift along it); monodromy at Gamma = 25.5: "
              f"mu_0 = {r.exponents['neutral']:.3e}")
    return Outcome(ex.imag, "reproduced" if ok else "not reproduced", reason,
                   Check("|Re mu_0| + |Im mu_0 - 1| from the monodromy at Gamma = 25.5",
                         abs(r.exponents["neutral"].real) + abs(r.exponents["neutral"].imag - 1), 1e-10))


@claim("floquet-f1", "Sec. III D, 2 pi f_1^+- = 1 +- sqrt 2; Fig. 6(a)", "f_1^+ = 1 + sqrt 2 (frequency of x(t) in units "
       "of the orbital frequency), value at Gamma = 25.5", paper_value=1 + np.sqrt(2))
def _f1():
    ex = mono.exact(GAMMA_EXP)
    freqs = floquet.x_frequencies("mpmath")(GAMMA_EXP)
    f_plus, f_minus = float(freqs["slow+"]), float(freqs["slow-"])
    rel = relative(f_plus, 1 + np.sqrt(2))
    asym = floquet.asymptotics()["large"]["slow+"]
    reason = (f"exact at Gamma = 25.5: f_1^+ = {f_plus:.6f}, f_1^- = {f_minus:.6f} (paper {1 + np.sqrt(2):.6f}, "
              f"{np.sqrt(2) - 1:.6f}; rel. diff. {rel:.1e}); derived lambda = {sp.sstr(asym)} shows the O(1/Gamma^2) "
              f"frequency shift and the decay 1/(2 Gamma) the paper calls O(1/Gamma)")
    return Outcome(f_plus, "reproduced" if rel < 0.01 else "not reproduced", reason,
                   Check("monodromy Im mu_slow+ against the exact root at Gamma = 25.5 (rel.)",
                         _monodromy_error(GAMMA_EXP, "slow+", "im"), 1e-8))


@claim("floquet-stability", "Sec. III D, Fig. 6(c)", "f_s always stable; f_1^+- stable and asymptotically neutral; "
       "the fourth exponent neutral, where 'the linear approach reaches its limit'")
def _stability():
    conds, holds = floquet.routh_hurwitz()
    gam = np.logspace(-3, 3, 25)
    sw = mono.sweep(gam)
    worst = max(float(np.max(sw["exponents"][m].real)) for m in ("fast", "slow+", "slow-"))
    reason = ("Routh-Hurwitz on Q(lambda): " + ", ".join(f"{k}: {sp.sstr(v)}" for k, v in conds.items())
              + f" hold for every Gamma > 0 ({holds}); the pair decays as 1/(2 Gamma) for large Gamma (asymptotically "
              "neutral, as stated); the only neutral mode is the phase shift along the orbit, so the linear analysis "
              "does establish orbital asymptotic stability: the paper's 'linear approach reaches its limit' is not supported")
    return Outcome(worst, "partly reproduced" if holds else "not reproduced", reason,
                   Check("largest Re mu of the non-neutral modes from the monodromy over 25 Gamma in [1e-3, 1e3] "
                         "(must be < 0; reported as max(0, value))", max(0.0, worst), 0.0))


def numeric_gamma_m() -> float:
    """Gamma maximising the slowest non-neutral decay rate, from the monodromy alone."""
    def slow_rate(g):
        r = mono.monodromy(g)
        return min(-r.exponents[m].real for m in ("fast", "slow+", "slow-"))
    res = scipy.optimize.minimize_scalar(lambda lg: -slow_rate(np.exp(lg)), bounds=(np.log(0.3), np.log(5.0)),
                                         method="bounded", options={"xatol": 1e-9})
    return float(np.exp(res.x))


@claim("gamma-m-linear", "Sec. III B, Fig. 4", "convergence is fastest at Gamma_m = 1.75", paper_value=1.75)
def _gamma_m():
    rate = floquet.convergence_rate()
    gm = float(rate["Gamma_m"])
    num = numeric_gamma_m()
    rel = relative(gm, 1.75)
    reason = (f"slowest non-neutral linear decay rate b(Gamma) peaks at Gamma_m = {sp.sstr(rate['Gamma_m'])} = {gm:.4f} "
              f"with b = {sp.sstr(rate['b_max'])} (T_R/T_c = 2 pi b = {2 * np.pi * float(rate['b_max']):.3f}); "
              f"{rel:.0%} from the paper's 1.75, which came from fits of transients (see gamma-m-transient)")
    return Outcome(gm, "reproduced" if rel < 0.05 else "not reproduced", reason,
                   Check("maximiser of the monodromy's slowest rate (bounded scalar search) against the closed form (rel.)",
                         relative(num, gm), 1e-5))
