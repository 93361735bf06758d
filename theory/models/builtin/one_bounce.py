"""The appendix's one-bounce model without its truncations: a delay equation, in SI units.

    m dV/dt = -kappa r - mu_0 V - C grad h,   h = h_0 J_0(k_F |x - r(t - T_F)|) at x = r(t),

with the wave force derived by SymPy (theory.onebounce): F = Ch_0 k_F J_1(k_F |Delta|) Delta/|Delta|,
Delta = r(t) - r(t - T_F). The delayed position r(t - T_F) is the model's one delay. Defaults: the
paper's drop (T_F, lambda_F, D, V_0 = 10 mm/s, T_V = 0.14 s, Gamma = 25.5; the density is assumed),
with mu_0 and C h_0 calibrated to T_V = m/gamma_0 and the exact free speed (theory.onebounce).
"""
import math

import mpmath

from rayleigh_walker.theory.paper import onebounce as ob
from rayleigh_walker.theory.paper import printed as paper
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.models.planar import PlanarModel


def _paper_drop():
    m = paper.ASSUMED_DENSITY * math.pi * paper.DROP_DIAMETER.si ** 3 / 6
    T_V, V_0, T_F = paper.T_V.si, paper.DROP_SPEED.si, paper.T_F.si
    k_F = 2 * math.pi / paper.LAMBDA_F.si
    kappa = m / (paper.GAMMA_EXPERIMENT.value * T_V) ** 2
    fmu, fch = ob.calibration_functions()
    with mpmath.workdps(30):
        mu_0, Ch_0 = float(fmu(m / T_V, k_F * V_0 * T_F, k_F, T_F)), float(fch(m / T_V, k_F * V_0 * T_F, k_F, T_F))
    return dict(zip(ob.PARAMS, (m, mu_0, Ch_0, k_F, T_F, kappa)))


F = ob.wave_force()
MODEL = PlanarModel(
    name="one-bounce",
    position=(ob.x, ob.y), velocity=(ob.vx, ob.vy),
    acceleration=tuple((-S.kappa * c - S.mu_0 * v + f) / S.m for c, v, f in zip((ob.x, ob.y), (ob.vx, ob.vy), F)),
    parameters=_paper_drop(),
    delayed=(ob.xd, ob.yd), delay=S.T_F,
    description="the appendix's one-bounce model, untruncated: a delay equation",
    units="SI: m, s, kg",
    search={"radius": (1e-7, 1.0), "speed": (1e-6, 10.0)},
    latex_names={ob.Ch_0: "C h_0", S.mu_0: r"\mu_0", S.kappa: r"\kappa", S.k_F: "k_F", S.T_F: "T_F"},
)
