"""Ledger entries of the one-bounce model: the orbit prefactor a and the Rayleigh reduction (issue 5)."""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from rayleigh_walker.numerics import memory
from rayleigh_walker.numerics import onebounce as N
from rayleigh_walker.theory import onebounce as ob
from rayleigh_walker.theory import symbols as S

from .claims import Check, Outcome, claim

A_PAPER, A_UNCERTAINTY = 1.2, 0.05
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
       "a = (R/lambda_F)/Lambda = R omega/V_0 ~ 1.2 +- 0.05, attributed to the radial part of the wave force",
       A_PAPER)
def _prefactor():
    p = N.WalkerParameters.paper()
    o = N.one_bounce_orbit(p)
    a = o.radius * p.omega / p.V_free
    a_series = float(ob.prefactor_function()(p.nu, p.eps))
    nu_needed = nu_for_prefactor(A_PAPER, p.eps)
    T_V_needed = p.T_V * p.nu / nu_needed
    verdict = "reproduced" if abs(a - A_PAPER) <= A_UNCERTAINTY else "not reproduced"
    reason = (f"one-bounce model of the paper's drop (T_F = {p.T_F} s, lambda_F = 4.75 mm, D = 600 um, V_0 = "
              f"{p.V_free * 1e3:.3g} mm/s, T_V = {p.T_V:.3g} s, Gamma = {p.Gamma:.3g}), exact orbit: R = "
              f"{o.radius * 1e3:.4g} mm, Omega/omega = {o.orbital_frequency / p.omega:.4f}, a = R omega/V_0 = {a:.4f} "
              f"(short-memory series sqrt(1 + nu/2) + O(eps^2): {a_series:.4f}; nu = mu_0 T_F/m = {p.nu:.3g}). "
              f"The radial wave force mu_0 V tan(Omega T_F/2) acts as an added mass mu_0 T_F/2 = {p.nu / 2:.3g} m: "
              f"T_V = 0.14 s at V_0 = 10 mm/s forces mu_0 = {p.mu_0 / p.gamma_0:.1f} gamma_0. a = 1.2 would need "
              f"nu = {nu_needed:.3g}, i.e. T_V = {T_V_needed:.3g} s at the same V_0")
    drift = orbit_drift(p, o)
    return Outcome(a, verdict, reason,
                   Check("delay integration (method of steps, rtol 1e-9) started on the derived orbit: "
                         "max |r/R - 1| over half an orbital period", drift, 1e-7))


@claim("rayleigh-reduction-one-bounce", "Sec. III A and Appendix",
       "T_F = 1/40 s << T_R > 1 s, so the horizontal dynamics of the one-bounce walker is the continuous "
       "Rayleigh equation (2) with gamma_0, V_0 of the appendix")
def _reduction():
    p = N.WalkerParameters.paper()
    pt = memory.sweep_point(p.eps, p.Gamma)
    ok = {"radius": abs(pt.radius_ratio - 1) <= 0.05, "rate": abs(pt.rate_ratio - 1) <= 0.05,
          "tone f_1^+": abs(pt.tone_one_bounce / pt.tone_rayleigh - 1) <= 0.01}
    n_ok = sum(ok.values())
    verdict = "reproduced" if n_ok == len(ok) else ("partly reproduced" if n_ok else "not reproduced")
    _, tr = memory.transient_comparison(TRANSIENT_EPS, TRANSIENT_GAMMA)
    ob_t = tr["one-bounce"]
    reason = (f"paper's drop at Gamma = {p.Gamma:.3g} (eps = omega T_F = {p.eps:.3g}, nu = mu_0 T_F/m = {pt.nu:.3g}): "
              f"one-bounce/Rayleigh radius {pt.radius_ratio:.4f}, orbital frequency {pt.frequency_ratio:.4f}, "
              f"slowest convergence rate {pt.rate_ratio:.4f}, f_1^+ {pt.tone_one_bounce:.5f} against "
              f"{pt.tone_rayleigh:.5f}; agree within 5% (radius, rate) / 1% (tone): "
              f"{', '.join(k for k, v in ok.items() if v) or 'none'}; differ: "
              f"{', '.join(k for k, v in ok.items() if not v) or 'none'}. T_F << T_R is not the criterion: the "
              f"radial balance needs nu << 1, i.e. eps << 1/(Gamma mu_0/gamma_0) = {pt.eps / pt.nu:.2g} here")
    rel = max(abs(ob_t.rate / ob_t.predicted_rate - 1), abs(ob_t.final_radius / ob_t.predicted_radius - 1),
              abs(ob_t.tone / ob_t.predicted_tone - 1))
    return Outcome(pt.radius_ratio, verdict, reason,
                   Check(f"delay-model transient at eps = {TRANSIENT_EPS}, Gamma = {TRANSIENT_GAMMA}: largest relative "
                         "difference of measured final radius, fitted rate and pencil f_1^+ from the derived ones",
                         rel, 1e-2))
