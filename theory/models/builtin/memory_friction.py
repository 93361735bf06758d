"""The steady-walking force of the path-memory model of Oza, Rosales & Bush (JFM 2013), matched to Rayleigh.

For straight walking x(s) = V s the memory integral of the wave force is done in closed form,
int_0^oo J_1(k_F V u) e^{-u/T_M} du = (1 - 1/sqrt(1 + (k_F V T_M)^2))/(k_F V), so the force along V/|V|
is F(V) = (m g A/T_F) (1 - 1/sqrt(1 + (k_F V T_M)^2))/V - D V (theory.paper.pathmemory derives it; here its form).
In the units of Eq. (3): F(v) = B (1 - 1/sqrt(1 + (z v)^2))/v - mu v with z = k_F V_0 T_M, B and mu
matched to Gamma v (1 - v^2) by the free speed and T_V (models/_friction.py). Defaults: Gamma = 25.5 and
z = k_F V_0 T_F Me with the paper's M = 7.
"""
import math

import sympy as sp

from rayleigh_walker.theory.paper import printed as paper
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.models.planar import PlanarModel
from rayleigh_walker.theory.models.builtin._friction import B, V, acceleration, matched, mu, v_x, v_y, x, y

z = sp.Symbol("z", positive=True)
LAW, MATCH = matched(B * (1 - 1 / sp.sqrt(1 + (z * V) ** 2)) / V - mu * V)

MODEL = PlanarModel(
    name="memory-friction",
    position=(x, y), velocity=(v_x, v_y),
    acceleration=acceleration(LAW),
    parameters={S.Gamma: paper.GAMMA_EXPERIMENT.value,
                z: 2 * math.pi / paper.LAMBDA_F.si * paper.DROP_SPEED.si * paper.T_F.si * paper.MEMORY.value},
    description="Eq. (3) with the steady-walking force of the path-memory model, "
                "B (1 - 1/sqrt(1 + (z v)^2))/v - mu v, matched to the Rayleigh law by the free speed and T_V",
    units="Eq. (3): time in 1/omega, lengths in V_0/omega, speeds in V_0",
    search={"radius": (1e-2, 1e2), "speed": (1e-2, 3.0)},
)
