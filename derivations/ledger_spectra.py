"""Ledger entries of the higher-order frequencies f_n^+ (Sec. III D, Fig. 6(a,b))."""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from rayleigh_walker.numerics import identify, spectral
from rayleigh_walker.numerics import transients as T
from rayleigh_walker.theory import tones

from .claims import Check, Outcome, claim, relative

GAMMA_EXP = 25.5
PAPER_ERR = 0.02                       # the paper's quoted uncertainty on f_2^+ and f_3^+
DT = 0.05


PENCIL_ORDER = 40      # fixed for every Gamma and n: the automatic order drops tones below ~1e-6 of the orbit
T_SKIP = 20.0          # the fast mode (decay ~2 Gamma) is gone by then


@lru_cache(maxsize=None)
def small_amplitude_tones(gamma: float, r0: float = 1.05, t_max: float = 300.0):
    """Matrix-pencil tones of x(t) on [T_SKIP, t_max] after a switch from a circle of radius r0."""
    tr = T.switch(r0, gamma, t_max, method="LSODA", rtol=1e-12, atol=1e-14)
    t = np.arange(T_SKIP, t_max, DT)
    found = spectral.estimate_tones(t, tr.sol(t)[0], order=PENCIL_ORDER)
    return tuple(identify.identify(found, identify.predicted_tones(gamma)))


@lru_cache(maxsize=None)
def large_transient_spectrum(gamma: float = GAMMA_EXP, r0: float = 2.0, t_max: float = 600.0):
    """Hann-windowed amplitude/phase spectrum of x(t) for the release from the edge (Fig. 2(b) protocol)."""
    tr = T.release_from_edge(gamma, r0=r0, t_max=t_max, method="LSODA", rtol=1e-11, atol=1e-13)
    t = np.arange(0.0, t_max, DT)
    x = tr.sol(t)[0]
    return spectral.amplitude_phase_spectrum(t, x - x.mean(), window="hann", pad=8)


def peak_near(spec, f0: float, half_width: float = 0.35) -> float:
    m = (spec.frequency > f0 - half_width) & (spec.frequency < f0 + half_width)
    return float(spec.frequency[m][np.argmax(spec.amplitude[m])])


def _fn_plus(n: int):
    paper = n + np.sqrt(n + 1)
    fam = tones.paper_comparison(GAMMA_EXP)["families"][n]
    origin = f"{n}*lambda_+"
    meas = {}
    for g in (3.0, GAMMA_EXP, 100.0):
        fam_g = tones.paper_comparison(g)["families"][n]
        hits = [i for i in small_amplitude_tones(g) if i.identified_as == origin]
        if hits:
            best = max(hits, key=lambda i: i.amplitude)
            meas[g] = (best.frequency, best.frequency_err, fam_g)
    large = {r0: peak_near(large_transient_spectrum(GAMMA_EXP, r0), fam) for r0 in (2.0, 3.0)}
    red = tones.reduced_peaks(0.3)
    if GAMMA_EXP in meas:
        f, err, _ = meas[GAMMA_EXP]
        check = Check(f"matrix-pencil tone '{origin}' (order {PENCIL_ORDER}, window [{T_SKIP:g}, 300]) of a small "
                      "transient (switch from r = 1.05) at Gamma = 25.5 against the derived 1 + n w (rel.)",
                      relative(f, fam), 1e-4)
    else:
        check = Check(f"matrix-pencil tone '{origin}' found in the small transient at Gamma = 25.5", float("inf"), 1e-4)
    off = abs(fam - paper)
    verdict = "not reproduced" if off > PAPER_ERR and check.passed else ("reproduced" if off <= PAPER_ERR else
                                                                         "partly reproduced")
    mtxt = "; ".join(f"Gamma = {g:g}: {f:.6f} +- {e:.1e} (derived {fg:.6f})" for g, (f, e, fg) in meas.items())
    form = tones.family_form(3)[0][n - 1]                              # f = |1 + Im(n lambda_+)| = 1 + n omega
    limit = tones.family_limits(3)[(0, n, 0)]["large"]["frequency_limit"]  # Gamma -> oo
    om_A = tones.lindstedt()["Omega_A"]
    reason = (f"harmonic balance to order 3: the order-{n} tone of the slow pair is {origin} -> f = {form} = "
              f"{fam:.4f} at Gamma = 25.5 (-> {limit} = {float(limit):.4f}), {off:.3f} from the paper's "
              f"{paper:.3f} (quoted +- {PAPER_ERR}); measured in small transients: {mtxt}. Large transients (release "
              f"from r = 2, 3; Hann FFT peak in units of the final orbit frequency): {large[2.0]:.3f}, {large[3.0]:.3f} "
              f"- the peak moves with amplitude (constant-speed limit: Omega_r = {om_A}; at A = 0.3 it sits "
              f"at {red['by_orbit'][n]:.3f} in orbit units, {red['by_f0'][n]:.3f} in units of <phi'>), so a measured "
              f"3.73 or 5.0 fixes an amplitude, not the law n + sqrt(n + 1)")
    return Outcome(fam, verdict, reason, check)


@claim("fn-plus-2", "Sec. III D, Fig. 6(b)", "higher-order frequency f_2^+ = 3.73 +- 0.02, from f_n^+ = n + sqrt(n + 1), "
       "at Gamma = 25.5", paper_value=2 + np.sqrt(3))
def _fn2():
    return _fn_plus(2)


@claim("fn-plus-3", "Sec. III D, Fig. 6(b)", "higher-order frequency f_3^+ = 5 +- 0.02, from f_n^+ = n + sqrt(n + 1), "
       "at Gamma = 25.5", paper_value=5.0)
def _fn3():
    return _fn_plus(3)
