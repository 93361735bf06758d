"""Ledger entries of the one-bounce model: the orbit prefactor a and the Rayleigh reduction (issue 5)."""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from rayleigh_walker.numerics.studies import memory
from rayleigh_walker.numerics.studies import onebounce as N
from rayleigh_walker.theory import paper_code
from rayleigh_walker.theory.paper import onebounce as ob
from rayleigh_walker.theory.paper import printed as paper
from rayleigh_walker.theory.machinery import symbols as S

from rayleigh_walker.derivations.ledger.claims import Outcome, claim
from rayleigh_walker.derivations.ledger.verdicts import Check, Tolerance, against, numeric

A = paper.PREFACTOR_A
#: what the paper resolves, for a comparison of two models that it does not quantify itself
RADIUS_RESOLUTION = Tolerance.named(A.uncertainty / A.value, f"orbit radii resolved to the stated a = {A} "
                                    f"({A.where}), relative {A.uncertainty / A.value:.1%}")
RATE_RESOLUTION = Tolerance.named(paper.T_V.uncertainty / paper.T_V.value,
                                  f"convergence rates resolved to the stated T_V = {paper.T_V} ({paper.T_V.where}), "
                                  f"relative {paper.T_V.uncertainty / paper.T_V.value:.1%}")
TONE_RESOLUTION = Tolerance.named(paper.F2_PLUS.uncertainty, f"tones resolved to the stated +- "
                                  f"{paper.F2_PLUS.uncertainty:g} of f_2^+, f_3^+ ({paper.F2_PLUS.where})")
#: the transient comparison shared with the figure (Gamma near Gamma_m, where transients are short)
TRANSIENT_EPS, TRANSIENT_GAMMA = 0.1, 1.06      # one of figures.MEMORY_TRANSIENT_EPS


def nu_for_prefactor(a: float, eps: float) -> float:
    """nu = mu_0 T_F/m that gives the prefactor a at eps, from the derived relation (linear in nu)."""
    rel, _ = ob.short_memory_prefactor()
    sol = sp.solve(rel, ob.nu)
    if len(sol) != 1:
        raise RuntimeError(f"prefactor relation not linear in nu: {sol}")
    return float(sol[0].subs({ob.a_pref: a, S.eps: eps}))


def orbit_drift(p: N.WalkerParameters, o: N.Orbit, periods: float = 0.5, rtol: float = 1e-9) -> float:
    """max |r/R - 1| of the delay model started on the derived orbit, over `periods` orbital periods."""
    t_max = periods * 2 * math.pi / o.orbital_frequency
    t = np.linspace(0, t_max, 400)
    tr = N.integrate(p, N.circle_history(o.radius, o.orbital_frequency), t_max, t_eval=t, rtol=rtol,
                     error_estimate=False)
    return float(np.max(np.abs(np.hypot(tr.state[0], tr.state[1]) / o.radius - 1)))


@claim("orbit-prefactor", "Sec. II B and Appendix",
       f"a = (R/lambda_F)/Lambda = R omega/V_0 ~ {A}, attributed to the radial part of the wave force", A)
def _prefactor():
    p = N.WalkerParameters.paper()
    o = N.one_bounce_orbit(p)
    a = o.radius * p.omega / p.V_free
    a_series = float(paper_code.onebounce_prefactor()(p.nu, p.eps))
    nu_needed = nu_for_prefactor(A.value, p.eps)
    T_V_needed = p.T_V * p.nu / nu_needed
    part = against("a of the one-bounce model of the paper's drop", a, A)
    reason = (f"one-bounce model of the paper's drop (T_F = {p.T_F} s, lambda_F = {paper.LAMBDA_F}, D = "
              f"{paper.DROP_DIAMETER.text} um, V_0 = {p.V_free * 1e3:.3g} mm/s, T_V = {p.T_V:.3g} s, Gamma = "
              f"{p.Gamma:.3g}), exact orbit: R = {o.radius * 1e3:.4g} mm, Omega/omega = "
              f"{o.orbital_frequency / p.omega:.4f}, a = R omega/V_0 = {a:.4f} "
              f"(short-memory series sqrt(1 + nu/2) + O(eps^2): {a_series:.4f}; nu = mu_0 T_F/m = {p.nu:.3g}). "
              f"The radial wave force mu_0 V tan(Omega T_F/2) acts as an added mass mu_0 T_F/2 = {p.nu / 2:.3g} m: "
              f"T_V = {p.T_V:.3g} s at V_0 = {p.V_free * 1e3:.3g} mm/s forces mu_0 = {p.mu_0 / p.gamma_0:.1f} gamma_0. "
              f"a = {A.text} would need nu = {nu_needed:.3g}, i.e. T_V = {T_V_needed:.3g} s at the same V_0")
    drift = orbit_drift(p, o)
    return Outcome(a, (part,), reason,
                   (Check("delay integration (method of steps, rtol 1e-9) started on the derived orbit: "
                          "max |r/R - 1| over half an orbital period", drift, 1e-7),),
                   numbers={"a": a, "a_series": a_series, "nu": p.nu, "mu0_over_gamma0": p.mu_0 / p.gamma_0,
                            "T_V_needed": T_V_needed},
                   summary=f"The one-bounce model of the paper's drop gives a = {a:.2f}, against the measured {A}; "
                           f"a = {A.text} would need T_V = {T_V_needed:.2g} s at the same V_0.")


@claim("rayleigh-reduction-one-bounce", "Sec. III A and Appendix",
       f"T_F = 1/40 s << T_R > {paper.T_R_MIN.text} s, so the horizontal dynamics of the one-bounce walker is the "
       "continuous Rayleigh equation (2) with gamma_0, V_0 of the appendix")
def _reduction():
    p = N.WalkerParameters.paper()
    pt = memory.sweep_point(p.eps, p.Gamma)
    parts = (numeric("radius", pt.radius_ratio, 1.0, RADIUS_RESOLUTION),
             numeric("convergence rate", pt.rate_ratio, 1.0, RATE_RESOLUTION),
             numeric("tone f_1^+", pt.tone_one_bounce, pt.tone_rayleigh, TONE_RESOLUTION))
    _, tr = memory.transient_comparison(TRANSIENT_EPS, TRANSIENT_GAMMA)
    ob_t = tr["one-bounce"]
    T_R = 2 * math.pi / p.omega
    separated = p.T_F / T_R <= paper.T_F.value / paper.T_R_MIN.value
    if separated and not parts[0].holds:
        verdict_text = (f"T_F/T_R = {p.T_F / T_R:.2g} is as small as the paper's bound, yet the radius differs: "
                        f"T_F << T_R is not sufficient; the radial balance needs nu << 1, i.e. eps << "
                        f"1/(Gamma mu_0/gamma_0) = {pt.eps / pt.nu:.2g} here")
    else:
        verdict_text = f"T_F/T_R = {p.T_F / T_R:.2g}"
    reason = (f"paper's drop at Gamma = {p.Gamma:.3g} (eps = omega T_F = {p.eps:.3g}, nu = mu_0 T_F/m = {pt.nu:.3g}): "
              f"one-bounce/Rayleigh radius {pt.radius_ratio:.4f}, orbital frequency {pt.frequency_ratio:.4f}, "
              f"slowest convergence rate {pt.rate_ratio:.4f}, f_1^+ {pt.tone_one_bounce:.5f} against "
              f"{pt.tone_rayleigh:.5f}. " + verdict_text)
    rel = max(abs(ob_t.rate / ob_t.predicted_rate - 1), abs(ob_t.final_radius / ob_t.predicted_radius - 1),
              abs(ob_t.tone / ob_t.predicted_tone - 1))
    return Outcome(pt.radius_ratio, parts, reason,
                   (Check(f"delay-model transient at eps = {TRANSIENT_EPS}, Gamma = {TRANSIENT_GAMMA}: largest relative "
                          "difference of measured final radius, fitted rate and pencil f_1^+ from the derived ones",
                          rel, 1e-2),),
                   numbers={"radius_ratio": pt.radius_ratio, "rate_ratio": pt.rate_ratio,
                            "tone_one_bounce": pt.tone_one_bounce, "tone_rayleigh": pt.tone_rayleigh,
                            "nu": pt.nu, "eps_bound": pt.eps / pt.nu, "T_F_over_T_R": p.T_F / T_R},
                   summary=f"At the paper's drop the one-bounce model's orbit radius is {pt.radius_ratio:.2f} times "
                           "its Rayleigh reduction's.")
