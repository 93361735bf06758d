"""A check of the rotating-frame linearisation used for the one-bounce model (theory.onebounce).

The same construction (r = Rot(Omega t) q, residual times Rot(-Omega t), Jacobians about q = (R, 0)),
applied to the Rayleigh force gamma_0 V (1 - V^2/V_0^2) without delay, must give the characteristic
polynomial that the harmonic balance of the paper's Floquet ansatz gives (theory.floquet):
lambda (lambda^3 + 2 Gamma lambda^2 + 4 lambda + 4 Gamma). Kept apart from the one-bounce derivation
so that it runs after the Floquet chain, in the process that already holds it.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import symbols as S
from .derived import Derived, Trace, compare
from .floquet import derive_polynomial
from .onebounce import rayleigh_rotating_check


@lru_cache(maxsize=None)
def derive() -> dict[str, Derived]:
    tr = Trace()
    tr.premise("Rayleigh force gamma_0 V (1 - V^2/V_0^2), no delay, on the orbit R = V_0/omega, Omega = omega, in the "
               "rotating frame of theory.onebounce", sp.Tuple(S.gamma_0, S.V_0, S.omega))
    poly = tr.record("linearise", "det(M_2 lambda^2 + M_1 lambda + M_0), time in 1/omega, gamma_0 = Gamma m omega, "
                     "made monic", rayleigh_rotating_check())
    _, fpoly = derive_polynomial()
    P = sp.Symbol("P")
    d = Derived("rotating-frame-rayleigh", "Sec. III D (Floquet) and beyond: the rotating-frame linearisation of the "
                "one-bounce model, applied to the Rayleigh force", sp.Eq(P, poly), tuple(tr.steps),
                compare(sp.Eq(P, poly), sp.Eq(P, sp.expand(fpoly.lhs)),
                        "equals the characteristic polynomial of the paper's Floquet ansatz (harmonic balance)"),
                ("characteristic-polynomial",))
    return {d.label: d}
