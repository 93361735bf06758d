"""The paper's model: the two-dimensional Rayleigh oscillator, Eq. (3), as derived from Eq. (2).

    x'' = -x + Gamma x' (1 - (x'^2 + y'^2)),   y'' = -y + Gamma y' (1 - (x'^2 + y'^2)).

Units of Eq. (3): time in 1/omega, lengths in V_0/omega, speeds in V_0. The acceleration is the
right-hand side of `theory.model`'s derived Eq. (3), not typed here; the printed forms of the paper
come from `theory.paper`. Default Gamma: the paper's experimental 25.5.
"""
from __future__ import annotations

import sympy as sp

from rayleigh_walker.theory.paper import printed as paper
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.paper.dimensionless import LENGTH_SCALE, TIME_SCALE, derive, x as x_fn, y as y_fn
from rayleigh_walker.theory.models.planar import PlanarModel

x, y, v_x, v_y = sp.symbols("x y v_x v_y", real=True)


def _acceleration():
    tau = S.tau
    eq3 = derive()["rayleigh-dimensionless"].equation
    jets = {x_fn(tau).diff(tau): v_x, y_fn(tau).diff(tau): v_y}
    pos = {x_fn(tau): x, y_fn(tau): y}
    return tuple(sp.expand(e.subs(jets).subs(pos)) for e in eq3.rhs)


MODEL = PlanarModel(
    name="rayleigh",
    position=(x, y),
    velocity=(v_x, v_y),
    acceleration=_acceleration(),
    parameters={S.Gamma: paper.GAMMA_EXPERIMENT.value},
    description="the paper's Eq. (3): the two-dimensional Rayleigh oscillator in a harmonic well",
    units="Eq. (3): time in 1/omega, lengths in V_0/omega, speeds in V_0",
    paper_forms=paper.RAYLEIGH_FORMS,
    mode_names={"rotation": "neutral", "real": "fast", "pair+": "slow+", "pair-": "slow-"},
    latex_names={S.Gamma: r"\Gamma", v_x: r"\dot{x}", v_y: r"\dot{y}"},
    scales={"length": LENGTH_SCALE, "time": TIME_SCALE},
)
