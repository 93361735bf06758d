"""The appendix's untruncated one-bounce law as an ODE force (no delay), matched to the Rayleigh law.

The appendix derives F_p = -mu_0 V + C h_0 k_F J_1(k_F V T_F) along V/|V| (theory.paper.propulsion, with the
chain-rule k_F) and truncates it to the Rayleigh form. Here it is kept whole: in the units of Eq. (3)
(speeds in the free speed V_0, time in 1/omega), F(v) = B J_1(z v) - mu v with z = k_F V_0 T_F, and B,
mu matched to Gamma v (1 - v^2) by the free speed and T_V (models/_friction.py). Defaults: the paper's
Gamma = 25.5 and its drop's z = k_F V_0 T_F (lambda_F = 4.75 mm, T_F = 0.025 s, V_0 = 10 mm/s).
"""
import math

import sympy as sp

from rayleigh_walker.theory.paper import printed as paper
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.models.planar import PlanarModel
from rayleigh_walker.theory.models.builtin._friction import B, V, acceleration, matched, mu, v_x, v_y, x, y

z = sp.Symbol("z", positive=True)
LAW, MATCH = matched(B * sp.besselj(1, z * V) - mu * V)

MODEL = PlanarModel(
    name="bessel-friction",
    position=(x, y), velocity=(v_x, v_y),
    acceleration=acceleration(LAW),
    parameters={S.Gamma: paper.GAMMA_EXPERIMENT.value,
                z: 2 * math.pi / paper.LAMBDA_F.si * paper.DROP_SPEED.si * paper.T_F.si},
    description="Eq. (3) with the appendix's untruncated one-bounce law B J_1(z v) - mu v (no delay), matched to "
                "the Rayleigh law by the free speed and T_V",
    units="Eq. (3): time in 1/omega, lengths in V_0/omega, speeds in V_0",
    search={"radius": (1e-2, 1e2), "speed": (1e-2, 3.0)},
)
