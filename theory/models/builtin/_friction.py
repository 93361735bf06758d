"""Friction laws F(V) along V/|V|, matched to the paper's Rayleigh law (for the friction-law models).

A law x'' = -x + F(|v|) v/|v| in the units of Eq. (3) is matched to the Rayleigh law Gamma v (1 - v^2) by
the same free speed, F(1) = 0, and the same relaxation time T_V of small speed perturbations,
F'(1) = d/dv [Gamma v (1 - v^2)] at v = 1 = -2 Gamma. SymPy solves these two conditions for the law's
two amplitudes (a propulsion B and a drag mu, both linear in them).
"""
from __future__ import annotations

import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S

x, y, v_x, v_y = sp.symbols("x y v_x v_y", real=True)
V = sp.Symbol("V", positive=True)
B, mu = sp.symbols("B mu_d", positive=True)


def rayleigh_law():
    return S.Gamma * V * (1 - V**2)


def matched(law):
    """law(V) with B and mu solved from F(1) = 0 and F'(1) = (Rayleigh law)'(1): returns (F, {B: .., mu: ..})."""
    conds = [sp.Eq(law.subs(V, 1), 0), sp.Eq(sp.diff(law, V).subs(V, 1), sp.diff(rayleigh_law(), V).subs(V, 1))]
    sol = sp.solve(conds, [B, mu], dict=True)
    if len(sol) != 1:
        raise RuntimeError(f"matching of {law} is not unique: {sol}")
    sol = {k: sp.simplify(v) for k, v in sol[0].items()}
    return law.subs(sol), sol


def acceleration(F):
    """(-x + F(|v|) v_x/|v|, -y + F(|v|) v_y/|v|): the harmonic well of Eq. (3) and the law F along v."""
    speed = sp.sqrt(v_x**2 + v_y**2)
    Fv = F.subs(V, speed)
    return (-x + Fv * v_x / speed, -y + Fv * v_y / speed)
