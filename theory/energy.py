"""The energy balance (Sec. III C): E = v^2/2 + r^2/2 and dE/dt = Gamma v^2 (1 - v^2), from Eq. (3).

The time derivative of E along Eq. (3) is computed by substituting the accelerations of Eq. (3);
the fixed points are the roots of dE/dt in v, and their stability is the sign of d(dE/dt)/d(v^2).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import symbols as S
from .derived import Derived, Trace, compare
from .model import derive as derive_model, x, y

v = sp.Symbol("v", nonnegative=True)       # dimensionless speed |v|
E = sp.Symbol("E", real=True)
Edot = sp.Symbol("Edot", real=True)
S.LATEX_NAMES.update({Edot: r"\dot{E}"})


@lru_cache(maxsize=None)
def derive() -> dict[str, Derived]:
    tau = S.tau
    eq3 = derive_model()["rayleigh-dimensionless"].equation
    xd, yd = x(tau).diff(tau), y(tau).diff(tau)
    tr = Trace()
    energy = tr.premise("E = v^2/2 + r^2/2 with v^2 = x'^2 + y'^2, r^2 = x^2 + y^2",
                        (xd**2 + yd**2) / 2 + (x(tau) ** 2 + y(tau) ** 2) / 2)
    dE = tr.apply("differentiate", "dE/dt", lambda e: e.diff(tau), energy)
    acc = {x(tau).diff(tau, 2): eq3.rhs[0], y(tau).diff(tau, 2): eq3.rhs[1]}
    dE = tr.apply("substitute", "accelerations x'', y'' from Eq. (3)", lambda e: sp.expand(e.subs(acc)), dE)
    vx, vy = sp.symbols("v_x v_y", real=True)
    in_v = tr.apply("substitute", "x' = v cos(phi), y' = v sin(phi)",
                    lambda e: sp.factor(sp.trigsimp(e.subs({xd: v * sp.cos(vx), yd: v * sp.sin(vx)}))), dE)
    if in_v.has(vx) or in_v.has(x(tau)):
        raise RuntimeError(f"dE/dt does not depend on the speed only: {in_v}")
    balance_eq = sp.Eq(Edot, in_v)
    balance = tr.done("energy-balance", "Sec. III C, dE/dt = Gamma v^2 (1 - v^2)", balance_eq,
                      compare(balance_eq, sp.Eq(Edot, S.Gamma * v**2 * (1 - v**2))),
                      ("rayleigh-dimensionless",))
    return {"energy-balance": balance}


@lru_cache(maxsize=None)
def fixed_points():
    """Roots of dE/dt in v >= 0, with the slope d(dE/dt)/d(v^2) there (negative = attracting)."""
    rhs = derive()["energy-balance"].rhs
    w = sp.Symbol("w", nonnegative=True)                # w = v^2
    in_w = sp.expand(rhs.subs(v, sp.sqrt(w)))
    slope = in_w.diff(w)
    out = []
    for root in sorted(sp.solve(sp.Eq(rhs, 0), v), key=lambda r: float(r)):
        s = sp.simplify(slope.subs(w, root**2))
        out.append({"v": root, "slope": s, "stable": bool(s.is_negative)})
    return out


def equipartition():
    """On the limit cycle (the stable root v of dE/dt, radius from the circular orbit): E_k and E_p."""
    from .orbits import derive as derive_orbits
    (v0,) = [p["v"] for p in fixed_points() if p["stable"]]
    r0 = derive_orbits()["circular-orbit"].rhs.subs({S.V_0: 1, S.omega: 1})
    return {"E_k": v0**2 / 2, "E_p": r0**2 / 2}


@lru_cache(maxsize=None)
def lambdified_balance(backend="numpy"):
    return sp.lambdify((v, S.Gamma), derive()["energy-balance"].rhs, modules=backend)
