"""Ledger entries of the foundation: the model reduction, the appendix, the energy, the orbit."""
from __future__ import annotations

import numpy as np
import scipy.optimize
import scipy.special
import sympy as sp

from rayleigh_walker.numerics.studies import rayleigh as ode
from rayleigh_walker.theory.steps import circular, energy
from rayleigh_walker.numerics.studies import onebounce as nob
from rayleigh_walker.theory.paper import dimensionless as model, printed as paper, propulsion
from rayleigh_walker.theory.models import get as get_model
from rayleigh_walker.theory.machinery import symbols as S

from rayleigh_walker.derivations.ledger.claims import Outcome, claim, relative
from rayleigh_walker.derivations.ledger.verdicts import Check, Tolerance, against, exact

#: the paper's drop speed of Fig. 2(c), used where a speed sets z = k_F V_0 T_F
V0_TYPICAL = paper.DROP_SPEED.si
#: the paper's model, Eq. (3), through the generic pipeline
PM = get_model("rayleigh")


def _printed_structure(cmp, derived_rhs) -> bool:
    """The derived and printed forms differ at most by a constant factor (no dependence on the variables)."""
    p = cmp.paper_form.rhs
    ratio = sp.simplify(derived_rhs / p)
    return not ratio.has(S.V, S.gamma_0, S.mu_0)


def _relation_text(cmp) -> str:
    if cmp.relation:
        inconsistent = "printed form: DIMENSIONALLY INCONSISTENT" in cmp.detail
        return (f"the printed form follows from the derived one under {cmp.relation}: the paper drops the k_F of "
                "grad J_0" + (", which makes it dimensionally inconsistent with F = -C grad h" if inconsistent else
                              "; both forms are dimensionally consistent"))
    return cmp.detail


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


def exact_speed_brentq(Ch0, kF, TF, mu0):
    """Independent root of -mu_0 V + C h_0 k_F J_1(k_F T_F V) = 0 with scipy j1 and brentq."""
    f = lambda V: -mu0 * V + Ch0 * kF * scipy.special.j1(kF * TF * V)
    vmax = scipy.special.jn_zeros(1, 1)[0] / (kF * TF)
    return scipy.optimize.brentq(f, vmax * 1e-6, vmax * (1 - 1e-9), xtol=1e-15, rtol=1e-14)


def energy_balance_error(Gamma=2.0, initial=(2.0, 0.0, 0.0, 0.3), t_max=30.0) -> float:
    """Max |dE/dt (central differences of E along the ODE solution) - Gamma v^2 (1 - v^2)|, relative."""
    tr = ode.integrate(Gamma, initial, t_max, rtol=1e-12, atol=1e-14)
    t = np.linspace(1.0, t_max - 1.0, 400)
    dt = 1e-4
    E = lambda s: 0.5 * (s[0] ** 2 + s[1] ** 2 + s[2] ** 2 + s[3] ** 2)
    dEdt = (E(tr.sol(t + dt)) - E(tr.sol(t - dt))) / (2 * dt)
    st = tr.sol(t)
    pred = energy.lambdified_balance(PM)(np.hypot(st[1], st[3]), Gamma)
    return float(np.max(np.abs(dEdt - pred)) / np.max(np.abs(pred)))


def attractor_radius(Gamma=1.0, initial=(2.0, 0.0, 0.0, 0.5), t_max=300.0):
    """Mean radius and speed over the last orbit of a long integration from far off the circle."""
    tr = ode.integrate(Gamma, initial, t_max, rtol=1e-11, atol=1e-13)
    t = np.linspace(t_max - 2 * np.pi, t_max, 200)
    st = tr.sol(t)
    return float(np.mean(np.hypot(st[0], st[2]))), float(np.mean(np.hypot(st[1], st[3])))


def circle_drift(Gamma=25.5, periods=50, sense=1) -> float:
    """Max deviation from (cos t, s sin t) over `periods` orbits, started on the circle. LSODA: at Gamma = 25.5 the
    radial root (~ -2 Gamma) makes the equation stiff, and DOP853 took 2.9 s a sense where LSODA at rtol 1e-12
    takes 0.37 s (deviation 1.3e-9 against DOP853's 3e-14 at rtol 1e-10, both far below the 1e-6 checked)."""
    T = 2 * np.pi * periods
    tr = ode.integrate(Gamma, (1.0, 0.0, 0.0, float(sense)), T, rtol=1e-12, atol=1e-14, method="LSODA")
    t = np.linspace(0, T, 5000)
    st = tr.sol(t)
    return float(max(np.max(np.abs(st[0] - np.cos(t))), np.max(np.abs(st[2] - sense * np.sin(t)))))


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

@claim("appendix-gamma0", "Appendix", "gamma_0 = k_F T_F C h_0/2 - mu_0, from F_wave = C h_0 J_1(k_F V T_F) V/|V|")
def _gamma0():
    d = propulsion.derive()
    wave, g0 = d["wave-force"], d["gamma0"]
    parts = (exact("F_wave along V/|V| with the Bessel factor J_1(k_F V T_F)",
                   _printed_structure(wave.comparison, wave.rhs)),
             exact("prefactor C h_0 of F_wave", wave.comparison.agrees, wave.comparison.detail),
             exact("gamma_0 = k_F T_F C h_0/2 - mu_0", g0.comparison.agrees, g0.comparison.detail))
    reason = (f"derived gamma_0 = {sp.sstr(g0.rhs)} from F_wave = {sp.sstr(wave.rhs)}; "
              + ("the derived forms equal the printed ones" if wave.comparison.agrees and g0.comparison.agrees
                 else _relation_text(g0.comparison)))
    err = wave_force_gradient_error()
    return Outcome(None, parts, reason,
                   (Check("derived F_wave against -C grad h by central differences of scipy j0 (max rel. diff.)",
                          err, 1e-6),),
                   numbers={"gradient_check": err},
                   summary=f"SymPy's gradient gives F_wave = {sp.sstr(wave.rhs)}; "
                           + ("the paper prints the same" if wave.comparison.agrees else
                              "for the paper's force and gamma_0, " + _relation_text(g0.comparison)) + ".")


@claim("appendix-free-speed", "Appendix", "V_0 = (16 gamma_0/(C h_0 (k_F T_F)^3))^(1/2), the cubic truncation")
def _free_speed():
    d = propulsion.derive()
    free, prop = d["free-speed"], d["propulsion-force"]
    kF = 2 * np.pi / paper.LAMBDA_F.si
    TF = paper.T_F.si
    z0 = kF * V0_TYPICAL * TF
    Ch0 = 1e-6                                               # arbitrary: only ratios matter
    mu0 = Ch0 * kF * scipy.special.j1(z0) / V0_TYPICAL       # so that the exact speed is V0_TYPICAL
    v_exact = nob.exact_free_speed(Ch0, 1.0, kF, TF, mu0)
    v_trunc = nob.truncated_free_speed(Ch0, 1.0, kF, TF, mu0)
    err_fn = sp.lambdify(S.z, propulsion.truncation_error()[0], modules="mpmath")
    err = float(err_fn(z0))
    series = propulsion.truncation_error()[1]
    parts = (exact("-mu_0 V + cubic F_wave has the Rayleigh form gamma_0 V (1 - V^2/V_0^2)", prop.comparison.agrees,
                   prop.comparison.detail),
             exact("V_0 = (16 gamma_0/(C h_0 (k_F T_F)^3))^(1/2)", free.comparison.agrees, free.comparison.detail))
    reason = (f"derived V_0 = {sp.sstr(free.rhs)}; "
              + ("it equals the printed form" if free.comparison.agrees else _relation_text(free.comparison))
              + f". Untruncated force at the paper's k_F V_0 T_F = {z0:.3f} (lambda_F = {paper.LAMBDA_F}, T_F = "
              f"{paper.T_F}, V_0 = {paper.DROP_SPEED}): the cubic V_0 is off by {err:+.2e} relative "
              f"(V_trunc/V_exact - 1 = {v_trunc / v_exact - 1:+.2e}; series {sp.sstr(series)})")
    chk = relative(v_exact, exact_speed_brentq(Ch0, kF, TF, mu0))
    return Outcome(err, parts, reason,
                   (Check("mpmath exact free speed against scipy brentq on j1 (rel. diff.)", chk, 1e-10),),
                   numbers={"z": z0, "truncation_error": err, "truncation_error_abs": abs(err)},
                   summary=f"The cubic truncation has the Rayleigh form; its V_0 is off from the exact free speed "
                           f"by {err:+.2e} at the paper's k_F V_0 T_F = {z0:.3f}.")


@claim("energy-balance", "Sec. III C", "dE/dt = Gamma v^2 (1 - v^2); fixed points v = 0 (unstable), v = +-1 (stable); "
       "equipartition on the limit cycle")
def _energy():
    d = energy.derive(PM)["energy-balance"]
    fps = energy.fixed_points(PM)
    eq = energy.equipartition(PM)
    parts = (exact("dE/dt = Gamma v^2 (1 - v^2)", d.comparison.agrees, d.comparison.detail),
             exact("fixed points v = 0 unstable, v = 1 stable", [(p["v"], p["stable"]) for p in fps] ==
                   [(0, False), (1, True)]),
             exact("equipartition E_k = E_p on the limit cycle", sp.simplify(eq["E_k"] - eq["E_p"]) == 0))
    reason = (f"derived dE/dt = {sp.sstr(d.rhs)} ({d.comparison.detail}); fixed points "
              + ", ".join(f"v = {p['v']} (slope {p['slope']}, {'stable' if p['stable'] else 'unstable'})" for p in fps)
              + f"; E_k = {eq['E_k']}, E_p = {eq['E_p']} on the cycle")
    err = energy_balance_error()
    return Outcome(None, parts, reason,
                   (Check("dE/dt by central differences along a DOP853 solution at Gamma = 2 (max rel. diff.)",
                          err, 1e-6),),
                   numbers={"ode_check": err},
                   summary=f"SymPy gives dE/dt = {sp.sstr(d.rhs)} from Eq. (3); a DOP853 run agrees to {err:.1e}.")


@claim("circular-orbit-radius", "Sec. II B, III C", "the attractor is the circle r = 1, |v| = 1 in both senses; "
       "R = V_0/omega", 1.0)
def _orbit():
    d = circular.derive(PM)["circular-orbit"]
    radii = {float(o[1]) for o in d.rhs} if d.rhs else {float("nan")}
    r_derived = radii.pop() if len(radii) == 1 else float("nan")
    r, v = attractor_radius()
    drift = max(circle_drift(sense=1), circle_drift(sense=-1))
    a_paper = Tolerance.printed(paper.PREFACTOR_A)
    excluded = abs(r_derived - paper.PREFACTOR_A.value) > a_paper.value
    reason = (f"derived: {sp.sstr(d.equation)} (a = 1, w = 1 for both senses, {d.comparison.detail}); a DOP853 run "
              f"from (2, 0, 0, 0.5) at Gamma = 1 ends at r = {r:.8f}, |v| = {v:.8f}; started on the circle at "
              f"Gamma = 25.5 it stays within {drift:.1e} over 50 orbits in either sense. "
              + (f"The measured a = {paper.PREFACTOR_A} (Sec. II B) excludes the Rayleigh model's a = {r_derived:g}"
                 if excluded else f"The measured a = {paper.PREFACTOR_A} (Sec. II B) includes the model's a = "
                                  f"{r_derived:g}"))
    return Outcome(r_derived, (exact("circle r = 1, |v| = 1 in both senses, R = V_0/omega", d.comparison.agrees,
                                     d.comparison.detail),), reason,
                   (Check("|r - 1| after 300 time units from r = 2", abs(r - 1.0), 1e-6),
                    Check("max deviation from the circle over 50 orbits, started on it, both senses", drift, 1e-6)),
                   numbers={"attractor_radius": r, "attractor_speed": v, "drift": drift},
                   summary=f"The only circular attractor of Eq. (3) is r = {r_derived:g}, |v| = 1, in both senses.")


@claim("gamma-m-conversion", "Sec. III B", f"1/omega_m = {paper.INVERSE_OMEGA_M.text} s/rad, or equivalently "
       f"Gamma_m = {paper.GAMMA_M.text}, with T_V = {paper.T_V.text} s", paper.GAMMA_M)
def _gamma_conversion():
    inv_w, T_V = paper.INVERSE_OMEGA_M, paper.T_V
    p = model.Parameters(omega=1 / inv_w.si, T_V=T_V.si)
    tol = gamma_m_tolerance()
    part = against("Gamma = 1/(omega_m T_V) from the printed 1/omega_m and T_V", p.Gamma, paper.GAMMA_M, tol)
    reason = (f"Gamma = 1/(omega T_V) (derived from Eq. (2)) gives {p.Gamma:.4f} for 1/omega = {inv_w} and T_V = "
              f"{T_V.text} s, {relative(p.Gamma, paper.GAMMA_M.value):.1%} from {paper.GAMMA_M.text}; the printed "
              f"inputs allow +- {tol.value:.3f}, which {'includes' if part.holds else 'excludes'} "
              f"{paper.GAMMA_M.text}")
    err = reduction_error()
    return Outcome(p.Gamma, (part,), reason,
                   (Check("Eq. (2) in SI against Eq. (3) after the derived scaling (max abs. diff., dimensionless)",
                          err, 1e-7),),
                   numbers={"Gamma_conversion": p.Gamma, "tolerance": tol.value, "inverse_omega_m": inv_w.value,
                            "T_V": T_V.value},
                   summary=f"1/omega_m = {inv_w.text} s/rad and T_V = {T_V.text} s give Gamma = {p.Gamma:.4f}; "
                           f"the printed {paper.GAMMA_M.text} is {'within' if part.holds else 'outside'} the "
                           f"+- {tol.value:.3f} the inputs allow.")


def gamma_m_tolerance() -> Tolerance:
    """Gamma_m = 1/(omega_m T_V): the stated T_V +- 0.01 s and the printed digits of 1/omega_m = 0.25,
    propagated linearly to the paper's 1.75."""
    inv_w, T_V = paper.INVERSE_OMEGA_M, paper.T_V
    rel = T_V.tolerance / T_V.value + inv_w.tolerance / inv_w.value
    return Tolerance.named(paper.GAMMA_M.value * rel,
                           f"Gamma_m = 1/(omega_m T_V) inherits T_V: {T_V.tolerance_reason} and 1/omega_m: "
                           f"{inv_w.tolerance_reason}, propagated linearly ({rel:.1%})")
