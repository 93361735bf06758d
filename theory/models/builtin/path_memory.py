"""The path-memory model of Oza, Rosales & Bush (JFM 2013) in a harmonic well, in SI units.

    m x'' + D x' = -m g grad h - kappa x,   h = (A/T_F) integral_0^oo J_0(k_F |x - x(t - sigma)|) e^{-sigma/T_M} d sigma,

T_M = T_F Me, with the wave force derived by SymPy (theory.pathmemory): x'' = -(D v + kappa x)/m +
integral b(x, x(t - sigma)) e^{-sigma/T_M} d sigma, b = (g A k_F/T_F) J_1(k_F |d|) d/|d|, d = x - x(t - sigma).

Defaults (our choice, stated): a drop of radius 0.4 mm in 20 cS silicone oil with the magnitudes of Oza et
al. (2013): m = 2.54e-7 kg, D = 1.99e-6 kg/s, wave amplitude A = 2.48 um, lambda_F = 4.75 mm, T_F = 0.025 s,
Me = 20, kappa = 1e-6 N/m (omega = 2.0 rad/s), g = 9.81 m/s^2. Its walking threshold is Me_W = 3.84.
"""
import math

from rayleigh_walker.theory.paper import pathmemory as pm
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.models.planar import PlanarModel

#: the stated drop (SI)
DROP = {S.m: 2.54e-7, pm.D: 1.99e-6, pm.A: 2.48e-6, S.k_F: 2 * math.pi / 4.75e-3, S.T_F: 0.025, pm.Me: 20.0,
        S.kappa: 1e-6, pm.g: 9.81}

MODEL = PlanarModel(
    name="path-memory",
    position=(pm.x, pm.y), velocity=(pm.vx, pm.vy),
    acceleration=tuple((-S.kappa * c - pm.D * v) / S.m for c, v in zip((pm.x, pm.y), (pm.vx, pm.vy))),
    parameters={s: DROP[s] for s in pm.PARAMS},
    memory=tuple(pm.memory_kernel()), lagged=pm.LAGGED, lag=pm.sigma, weight=pm.weight(),
    description="the path-memory (integro-differential) model of Oza et al. (2013) in a harmonic well",
    units="SI: m, s, kg",
    latex_names={pm.D: "D", pm.A: "A", pm.Me: r"\mathrm{Me}", S.kappa: r"\kappa", S.k_F: "k_F", S.T_F: "T_F",
                 pm.sigma: r"\sigma", pm.xs: r"x(t-\sigma)", pm.ys: r"y(t-\sigma)"},
)
