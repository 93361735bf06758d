"""Circular attractors (Sec. II B and III C): r = 1, |v| = 1, in both senses of rotation.

The trial solution x = cos(t + psi), y = s sin(t + psi) with s = +-1 is substituted into Eq. (3)
with an unknown radius a and angular frequency w: x = a cos(w t + psi), y = s a sin(w t + psi).
The residual vanishes for every t exactly when w = 1 (the well) and a w = 1 (the speed); in
physical units, R = V_0/omega (the Rayleigh model's radius; the paper's measured a ~ 1.2 is outside it).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import symbols as S
from .derived import Derived, Trace, compare
from .trig import reduce_sin_powers
from .model import LENGTH_SCALE, derive as derive_model, x, y

a, w, psi = sp.symbols("a w psi", positive=True)
s = sp.Symbol("s", real=True)          # sense of rotation, +1 anticlockwise, -1 clockwise
r_sym = sp.Symbol("r", positive=True)
R_sym = sp.Symbol("R", positive=True)


phase = sp.Symbol("phi")                # w t + psi


def _residual(s_val):
    """Residual of Eq. (3) on the trial circle, written in the phase phi = w t + psi."""
    tau = S.tau
    eq3 = derive_model()["rayleigh-dimensionless"].equation
    trial = {x(tau): a * sp.cos(w * tau + psi), y(tau): s_val * a * sp.sin(w * tau + psi)}
    res = (eq3.lhs - eq3.rhs).subs(trial).doit()
    return res.applyfunc(lambda e: reduce_sin_powers(e.subs(tau, (phase - psi) / w), phase))


@lru_cache(maxsize=None)
def derive() -> dict[str, Derived]:
    tr = Trace()
    tr.premise("trial circle x = a cos(w t + psi), y = s a sin(w t + psi), s = +-1, in Eq. (3)",
               sp.Tuple(a * sp.cos(w * S.tau + psi), s * a * sp.sin(w * S.tau + psi)))
    sols_by_sense = {}
    for sense in (1, -1):
        res = tr.record("substitute", f"residual of Eq. (3) in the phase phi = w t + psi (sin^2 = 1 - cos^2), sense s = {sense:+d}", _residual(sense))
        # the residual is A cos(w t + psi) + B sin(w t + psi) in each row: both coefficients vanish
        eqs = []
        for row in res:
            c, sn = sp.expand(row.coeff(sp.cos(phase))), sp.expand(row.coeff(sp.sin(phase)))
            if sp.expand(row - c * sp.cos(phase) - sn * sp.sin(phase)) != 0:
                raise RuntimeError(f"residual is not A cos(phi) + B sin(phi): {row}")
            eqs += [c, sn]
        eqs = [e for e in {sp.factor(e) for e in eqs} if e != 0]
        tr.record("collect", f"coefficients of cos and sin of the phase (s = {sense:+d}) must vanish",
                  sp.Tuple(*eqs))
        sol = sp.solve(eqs, [a, w], dict=True)
        tr.record("solve", f"positive solutions for (a, w), s = {sense:+d}", sp.Tuple(*[sp.Tuple(d[a], d[w]) for d in sol]))
        sols_by_sense[sense] = sol
    if any(len(sol) != 1 for sol in sols_by_sense.values()) or sols_by_sense[1] != sols_by_sense[-1]:
        raise RuntimeError(f"unexpected circular orbits: {sols_by_sense}")
    (sol,) = sols_by_sense[1]
    v_circle = sp.sqrt(sum(c.diff(S.tau) ** 2 for c in (sol[a] * sp.cos(sol[w] * S.tau + psi),
                                                        sol[a] * sp.sin(sol[w] * S.tau + psi))))
    speed = sp.simplify(v_circle)
    tr.record("identify", f"both senses: a = {sol[a]}, w = {sol[w]}; speed |v| = a w", speed)
    orbit_eq = sp.Eq(r_sym, sol[a])
    # physical radius: the model's length scale (V_0/omega) times the dimensionless radius a
    R_phys = sp.Eq(R_sym, orbit_eq.rhs * LENGTH_SCALE)
    tr.record("substitute", f"lengths in units of {sp.sstr(LENGTH_SCALE)} (the scaling of Eq. (3)): R = a V_0/omega",
              R_phys)
    orbit = tr.done("circular-orbit", "Sec. II B and III C, r = 1, v = +-1; R = V_0/omega", R_phys,
                    compare(R_phys, sp.Eq(R_sym, S.V_0 / S.omega)), ("rayleigh-dimensionless",))
    return {"circular-orbit": orbit}


def orbit_solution(sense: int = 1, psi_value=0):
    """The circle as sympy expressions (x(t), y(t)) for sense +1 or -1."""
    return (sp.cos(S.tau + psi_value), sense * sp.sin(S.tau + psi_value))
