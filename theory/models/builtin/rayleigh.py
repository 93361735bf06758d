"""The paper's model: the two-dimensional Rayleigh oscillator, Eq. (3), as derived from Eq. (2).

    x'' = -x + Gamma x' (1 - (x'^2 + y'^2)),   y'' = -y + Gamma y' (1 - (x'^2 + y'^2)).

Units of Eq. (3): time in 1/omega, lengths in V_0/omega, speeds in V_0. The acceleration is the
right-hand side of `theory.paper.dimensionless`'s derived Eq. (3), not typed here; the printed forms of the paper
come from `theory.paper.printed`. Default Gamma: the paper's experimental 25.5.

The model is built where Eq. (3) is derived (theory.paper.dimensionless.planar_model); this file names it.
"""
from rayleigh_walker.theory.paper.dimensionless import planar_model

MODEL = planar_model()
