"""The appendix's one-bounce model without its truncations: a delay equation, in SI units.

    m dV/dt = -kappa r - mu_0 V - C grad h,   h = h_0 J_0(k_F |x - r(t - T_F)|) at x = r(t),

with the wave force derived by SymPy (theory.paper.onebounce): F = Ch_0 k_F J_1(k_F |Delta|) Delta/|Delta|,
Delta = r(t) - r(t - T_F). The delayed position r(t - T_F) is the model's one delay. Defaults: the
paper's drop (T_F, lambda_F, D, V_0 = 10 mm/s, T_V = 0.14 s, Gamma = 25.5; the density is assumed),
with mu_0 and C h_0 calibrated to T_V = m/gamma_0 and the exact free speed (theory.paper.onebounce).

The model is built where its wave force is derived (theory.paper.onebounce.model); this file names it.
"""
from rayleigh_walker.theory.paper import onebounce as ob

MODEL = ob.model()
