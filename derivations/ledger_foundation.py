"""Ledger entries of the foundation: the model reduction, the appendix, the energy, the orbit."""
from __future__ import annotations

import numpy as np
import scipy.optimize
import scipy.special
import sympy as sp

from rayleigh_walker.numerics import ode
from rayleigh_walker.theory import energy, model, orbits, propulsion
from rayleigh_walker.theory import symbols as S

from .claims import Check, Outcome, claim, relative, verdict_by_agreement

# the paper's numbers (Sec. II A, III B)
LAMBDA_F, T_F_PAPER, T_V_PAPER, V0_TYPICAL = 4.75e-3, 0.025, 0.14, 10e-3


def _appendix_verdict(cmp) -> tuple[str, str]:
    if cmp.agrees:
        return "reproduced", "derived form equals the printed one"
    if cmp.relation:
        return "partly reproduced", (f"same structure, but the printed form follows from the derived one only under "
                                     f"{cmp.relation}: the paper drops the k_F of grad J_0 and its F_wave, gamma_0, V_0 "
                                     "are dimensionally inconsistent with F = -C grad h")
    return "not reproduced", cmp.detail


def wave_force_gradient_error(seed: int = 0) -> float:
    """Max relative difference of the derived force against -C grad h by central differences (scipy j0)."""
    d = propulsion.derive()["wave-force"]
    pars = {S.C: 1.7, S.h_0: 0.6, S.k_F: 3.1, S.T_F: 0.23}
    F = sp.lambdify(S.V, d.rhs.subs(pars), modules=["scipy", "numpy"])
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(20):
        V, th = rng.uniform(0.05, 4.0), rng.uniform(0, 2 * np.pi)
        r = rng.normal(size=2)
        p = r - V * 0.23 * np.array([np.cos(th), np.sin(th)])
        hf = lambda X: 0.6 * scipy.special.j0(3.1 * np.hypot(*(X - p)))
        step = 1e-6
        grad = np.array([(hf(r + step * e) - hf(r - step * e)) / (2 * step) for e in np.eye(2)])
        Fnum = -1.7 * grad
        Ft = Fnum @ np.array([np.cos(th), np.sin(th)])
        Fn = Fnum @ np.array([-np.sin(th), np.cos(th)])
        worst = max(worst, abs(Ft - F(V)) / abs(F(V)), abs(Fn) / abs(F(V)))
    return worst


@claim("appendix-gamma0", "Appendix", "gamma_0 = k_F T_F C h_0/2 - mu_0, from F_wave = C h_0 J_1(k_F V T_F) V/|V|")
def _gamma0():
    d = propulsion.derive()
    verdict, why = _appendix_verdict(d["gamma0"].comparison)
    wave_v, _ = _appendix_verdict(d["wave-force"].comparison)
    reason = (f"derived gamma_0 = {sp.sstr(d['gamma0'].rhs)} from F_wave = {sp.sstr(d['wave-force'].rhs)}; "
              f"{why}")
    return Outcome(None, verdict, reason,
                   Check("derived F_wave against -C grad h by central differences of scipy j0 (max rel. diff.)",
                         wave_force_gradient_error(), 1e-6))


def exact_speed_brentq(Ch0, kF, TF, mu0):
    """Independent root of -mu_0 V + C h_0 k_F J_1(k_F T_F V) = 0 with scipy j1 and brentq."""
    f = lambda V: -mu0 * V + Ch0 * kF * scipy.special.j1(kF * TF * V)
    vmax = scipy.special.jn_zeros(1, 1)[0] / (kF * TF)
    return scipy.optimize.brentq(f, vmax * 1e-6, vmax * (1 - 1e-9), xtol=1e-15, rtol=1e-14)


@claim("appendix-free-speed", "Appendix", "V_0 = (16 gamma_0/(C h_0 (k_F T_F)^3))^(1/2), the cubic truncation")
def _free_speed():
    d = propulsion.derive()
    verdict, why = _appendix_verdict(d["free-speed"].comparison)
    kF = 2 * np.pi / LAMBDA_F
    z0 = kF * V0_TYPICAL * T_F_PAPER
    Ch0 = 1e-6                                               # arbitrary: only ratios matter
    mu0 = Ch0 * kF * scipy.special.j1(z0) / V0_TYPICAL       # so that the exact speed is 10 mm/s
    v_exact = propulsion.exact_free_speed(Ch0, 1.0, kF, T_F_PAPER, mu0)
    v_trunc = propulsion.truncated_free_speed(Ch0, 1.0, kF, T_F_PAPER, mu0)
    err_fn = sp.lambdify(S.z, propulsion.truncation_error()[0], modules="mpmath")
    err = float(err_fn(z0))
    series = propulsion.truncation_error()[1]
    reason = (f"derived V_0 = {sp.sstr(d['free-speed'].rhs)}; {why}. Untruncated force at the paper's "
              f"k_F V_0 T_F = {z0:.3f} (lambda_F = 4.75 mm, T_F = 0.025 s, V_0 = 10 mm/s): the cubic V_0 is off by "
              f"{err:+.2e} relative (V_trunc/V_exact - 1 = {v_trunc / v_exact - 1:+.2e}; series {sp.sstr(series)})")
    return Outcome(err, verdict, reason,
                   Check("mpmath exact free speed against scipy brentq on j1 (rel. diff.)",
                         relative(v_exact, exact_speed_brentq(Ch0, kF, T_F_PAPER, mu0)), 1e-10))


def energy_balance_error(Gamma=2.0, initial=(2.0, 0.0, 0.0, 0.3), t_max=30.0) -> float:
    """Max |dE/dt (central differences of E along the ODE solution) - Gamma v^2 (1 - v^2)|, relative."""
    tr = ode.integrate(Gamma, initial, t_max, rtol=1e-12, atol=1e-14)
    t = np.linspace(1.0, t_max - 1.0, 400)
    dt = 1e-4
    E = lambda s: 0.5 * (s[0] ** 2 + s[1] ** 2 + s[2] ** 2 + s[3] ** 2)
    dEdt = (E(tr.sol(t + dt)) - E(tr.sol(t - dt))) / (2 * dt)
    st = tr.sol(t)
    pred = energy.lambdified_balance()(np.hypot(st[1], st[3]), Gamma)
    return float(np.max(np.abs(dEdt - pred)) / np.max(np.abs(pred)))


@claim("energy-balance", "Sec. III C", "dE/dt = Gamma v^2 (1 - v^2); fixed points v = 0 (unstable), v = +-1 (stable); "
       "equipartition on the limit cycle")
def _energy():
    d = energy.derive()["energy-balance"]
    fps = energy.fixed_points()
    eq = energy.equipartition()
    ok = d.comparison.agrees and [p["stable"] for p in fps] == [False, True] and eq["E_k"] == eq["E_p"]
    reason = (f"derived dE/dt = {sp.sstr(d.rhs)} ({d.comparison.detail}); fixed points "
              + ", ".join(f"v = {p['v']} (slope {p['slope']}, {'stable' if p['stable'] else 'unstable'})" for p in fps)
              + f"; E_k = {eq['E_k']}, E_p = {eq['E_p']} on the cycle")
    return Outcome(None, "reproduced" if ok else "not reproduced", reason,
                   Check("dE/dt by central differences along a DOP853 solution at Gamma = 2 (max rel. diff.)",
                         energy_balance_error(), 1e-6))


def attractor_radius(Gamma=1.0, initial=(2.0, 0.0, 0.0, 0.5), t_max=300.0):
    """Mean radius and speed over the last orbit of a long integration from far off the circle."""
    tr = ode.integrate(Gamma, initial, t_max, rtol=1e-11, atol=1e-13)
    t = np.linspace(t_max - 2 * np.pi, t_max, 200)
    st = tr.sol(t)
    return float(np.mean(np.hypot(st[0], st[2]))), float(np.mean(np.hypot(st[1], st[3])))


def circle_drift(Gamma=25.5, periods=50, sense=1) -> float:
    """Max deviation from (cos t, s sin t) over `periods` orbits, started on the circle."""
    T = 2 * np.pi * periods
    tr = ode.integrate(Gamma, (1.0, 0.0, 0.0, float(sense)), T, rtol=1e-10, atol=1e-12)
    t = np.linspace(0, T, 5000)
    st = tr.sol(t)
    return float(max(np.max(np.abs(st[0] - np.cos(t))), np.max(np.abs(st[2] - sense * np.sin(t)))))


@claim("circular-orbit-radius", "Sec. II B, III C", "the attractor is the circle r = 1, |v| = 1 in both senses; "
       "R = V_0/omega", paper_value=1.0)
def _orbit():
    d = orbits.derive()["circular-orbit"]
    r, v = attractor_radius()
    drift = max(circle_drift(sense=1), circle_drift(sense=-1))
    reason = (f"derived: {sp.sstr(d.equation)} (a = 1, w = 1 for both senses, {d.comparison.detail}); a DOP853 run "
              f"from (2, 0, 0, 0.5) at Gamma = 1 ends at r = {r:.8f}, |v| = {v:.8f}; started on the circle at "
              f"Gamma = 25.5 it stays within {drift:.1e} over 50 orbits in either sense. The measured a ~ 1.2 (Sec. II B) lies "
              "outside the Rayleigh model")
    return Outcome(r, verdict_by_agreement(relative(r, 1.0), 1e-6, None) if d.comparison.agrees else "not reproduced",
                   reason, Check("|r - 1| after 300 time units from r = 2", abs(r - 1.0), 1e-6))


def reduction_error(Gamma=2.5, t_phys_periods=6.0) -> float:
    """Integrate Eq. (2) in SI and Eq. (3), map the SI solution to dimensionless units, compare."""
    p = model.Parameters.from_dimensionless(Gamma)
    X0 = np.array([1.7 * p.R, 0.0, -0.2 * p.R, 0.4 * p.V_0])
    T = t_phys_periods * p.T_R
    phys = ode.integrate_physical(p, X0, T, rtol=1e-12, atol=1e-16)
    d0 = [X0[0] / p.R, X0[1] / p.V_0, X0[2] / p.R, X0[3] / p.V_0]
    dim = ode.integrate(p.Gamma, d0, T * p.omega, rtol=1e-12, atol=1e-14)
    t = np.linspace(0, T, 500)
    sp_ = phys.sol(t)
    sd = dim.sol(p.to_dimensionless(t=t)["t"])
    mapped = np.array([sp_[0] / p.R, sp_[1] / p.V_0, sp_[2] / p.R, sp_[3] / p.V_0])
    return float(np.max(np.abs(mapped - sd)))


@claim("gamma-m-conversion", "Sec. III B", "1/omega_m = 0.25 s/rad, or equivalently Gamma_m = 1.75, with T_V = 0.14 s",
       paper_value=1.75)
def _gamma_conversion():
    p = model.Parameters(omega=1 / 0.25, T_V=T_V_PAPER)
    lo, hi = model.Parameters(omega=4.0, T_V=0.15).Gamma, model.Parameters(omega=4.0, T_V=0.13).Gamma
    rel = relative(p.Gamma, 1.75)
    ok = lo <= 1.75 <= hi
    reason = (f"Gamma = 1/(omega T_V) (derived from Eq. (2)) gives {p.Gamma:.4f} for 1/omega = 0.25 s, T_V = 0.14 s "
              f"({rel:.1%} from 1.75); with the paper's T_V = 0.14 +- 0.01 s the range is [{lo:.3f}, {hi:.3f}], "
              f"{'which contains' if ok else 'which excludes'} 1.75")
    return Outcome(p.Gamma, "reproduced" if ok else "not reproduced", reason,
                   Check("Eq. (2) in SI against Eq. (3) after the derived scaling (max abs. diff., dimensionless)",
                         reduction_error(), 1e-7))
