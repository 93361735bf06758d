"""Ledger entries of the transients: convergence time (Fig. 4) and the regimes of Fig. 3."""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from rayleigh_walker.numerics import transients as T
from rayleigh_walker.theory import floquet

from .claims import Check, Outcome, claim, relative

FIG4_GAMMAS = np.logspace(np.log10(0.05), np.log10(50.0), 40)


@lru_cache(maxsize=None)
def fig4_sweep(r0: float = 1.3, upper: float = 3e-2, lower: float = 1e-6):
    """The Fig. 4 sweep (switch from a circle of radius r0), shared by the claim and the figure."""
    s = T.convergence_sweep(FIG4_GAMMAS, r0=r0, upper=upper, lower=lower, workers=2)
    return s, T.fastest_convergence(s["Gamma"], s["rate"])


@claim("gamma-m-transient", "Sec. III B, Fig. 4", "convergence is fastest at Gamma_m = 1.75 (exponential fits of the "
       "radius; 1/omega_m = 0.25 s with T_V = 0.14 s)", paper_value=1.75)
def _gamma_m_transient():
    s, best = fig4_sweep()
    lin = float(floquet.convergence_rate()["Gamma_m"])
    big = T.convergence_sweep(FIG4_GAMMAS[(FIG4_GAMMAS > 0.2) & (FIG4_GAMMAS < 10)], r0=2.0, upper=0.3, lower=1e-3,
                              workers=2)
    best_big = T.fastest_convergence(big["Gamma"], big["rate"])
    rel = relative(best.Gamma, 1.75)
    reason = (f"fits of |r - 1| (one-period running max, window {s['upper']:g} > e > {s['lower']:g}) after a switch "
              f"from r = 1.3, 40 Gamma in [0.05, 50]: fastest at Gamma = {best.Gamma:.3f} (R/V_0 = "
              f"{best.Gamma * 0.14:.3f} s with T_V = 0.14 s), T_R/T_c = {best.T_R_over_T_c:.3f}; a large-amplitude "
              f"window (r = 2, 0.3 > e > 1e-3) gives {best_big.Gamma:.3f}. Linear theory: {lin:.4f}. Both are "
              f"{rel:.0%} below the paper's 1.75 (1/omega_m = 0.25 s would need T_V = {0.25 / best.Gamma:.3f} s)")
    return Outcome(best.Gamma, "reproduced" if rel < 0.05 else "not reproduced", reason,
                   Check("transient Gamma_m against the linear closed form 3 sqrt 2/4 (rel.)", relative(best.Gamma, lin),
                         0.02))


def averaging_factor(Gamma: float) -> float:
    """|<cos(w t)>| over one orbit 2 pi for the slow pair's rotating-frame frequency w(Gamma)."""
    ex = floquet.lambdified_exponents()(np.array([Gamma]))
    w = float(ex["slow+"].imag[0] + 1.0)
    return abs(np.sin(w * np.pi) / (w * np.pi))


@lru_cache(maxsize=None)
def fig3():
    return T.fig3_cases()


@claim("transient-regimes", "Sec. II C, Fig. 3", "small orbits (R_1 = 0.4 mm, Gamma_1 < Gamma_m): the radius converges "
       "without overshoot; large orbits (R_2 = 4.8 mm, Gamma_2 > Gamma_m): damped oscillations about the final radius; "
       "value: overshoots of the small-orbit case", paper_value=0.0)
def _regimes():
    cases = fig3()
    reg = {k: T.regime(c.trajectory) for k, c in cases.items()}
    small, large = cases["to_R1"], cases["to_R2"]
    ex = floquet.lambdified_exponents()(np.array([small.Gamma, large.Gamma]))
    w = ex["slow+"].imag + 1.0
    b = -ex["slow+"].real
    a = -ex["fast"].real
    af = [averaging_factor(small.Gamma), averaging_factor(large.Gamma)]
    rs, rl = reg["to_R1"], reg["to_R2"]
    ok_large = rl.regime == "oscillatory"
    ok_small = rs.n_overshoots == 0
    verdict = "reproduced" if ok_small and ok_large else ("partly reproduced" if ok_large or ok_small else "not reproduced")
    reason = (f"orbit-averaged radius (2 pi moving mean): Fig. 3(b) case Gamma = {small.Gamma:.3f} from r = {small.r0:g}: "
              f"{rs.regime}, {rs.n_overshoots} overshoot(s), first {rs.first_overshoot:.3f}; Fig. 3(c) case Gamma = "
              f"{large.Gamma:.3f} from r = {large.r0:.4f}: {rl.regime}, {rl.n_overshoots} crossings. Floquet modes: the "
              f"radius carries the real mode (rate {a[0]:.3f} / {a[1]:.3f}, monotone) and the pair (rate {b[0]:.3f} / "
              f"{b[1]:.3f}, rotating-frame frequency w = {w[0]:.3f} / {w[1]:.3f}); averaging over an orbit multiplies the "
              f"pair by |sin(w pi)/(w pi)| = {af[0]:.3f} / {af[1]:.3f}: near w = 2 (small Gamma) the pair's "
              "oscillation averages out and the mean radius follows the monotone mode, at large Gamma it survives as "
              "damped oscillations")
    return Outcome(float(rs.n_overshoots), verdict, reason,
                   Check("large-orbit case oscillates and small-orbit averaging factor < large-orbit one (0 = yes)",
                         0.0 if (ok_large and af[0] < af[1]) else 1.0, 0.0))
