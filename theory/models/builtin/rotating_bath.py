"""A walker on a bath rotating at Omega_b, seen in the rotating frame (Fort et al., PNAS 2010), in the units of Eq. (3).

    x'' = -c x + Gamma x' (1 - v^2) + 2 Omega_b y',   y'' = -c y + Gamma y' (1 - v^2) - 2 Omega_b x':

Eq. (3) plus the Coriolis acceleration -2 Omega_b z x v (Omega_b in units of the time unit's frequency),
with the harmonic well of strength c optional (c = 1: the paper's well; c = 0: no well, Fort's setting).
Chiral: the two senses of rotation have different orbits and roots.
"""
import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.models.planar import PlanarModel

x, y, v_x, v_y = sp.symbols("x y v_x v_y", real=True)
Omega_b = sp.Symbol("Omega_b", real=True)
c = sp.Symbol("c", nonnegative=True)
v2 = v_x**2 + v_y**2

MODEL = PlanarModel(
    name="rotating-bath",
    position=(x, y), velocity=(v_x, v_y),
    acceleration=(-c * x + S.Gamma * v_x * (1 - v2) + 2 * Omega_b * v_y,
                  -c * y + S.Gamma * v_y * (1 - v2) - 2 * Omega_b * v_x),
    parameters={S.Gamma: 2, Omega_b: sp.Rational(1, 2), c: 1},
    description="Eq. (3) in a bath rotating at Omega_b: the Coriolis acceleration -2 Omega_b z x v, well c r optional",
    units="Eq. (3): time in 1/omega, lengths in V_0/omega, speeds in V_0 (Omega_b in units of omega)",
    latex_names={Omega_b: r"\Omega_b"},
)
