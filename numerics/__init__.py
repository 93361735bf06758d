"""Numerical twins of the derived results (NumPy/SciPy/mpmath).

* `methods/`: generic methods, each for any model or any input: ODE and delay integration, the argument
  principle, spectral analysis, the structured monodromy, circular orbits and stability from a compiled
  model, tones from its rotating-frame rows, the one map for sweeps (`parallel`).
* `studies/`: studies of one model each: the paper's Floquet exponents and transients, the one-bounce
  model, the friction laws, the memory sweeps, the path-memory model, tone identification.

Everything uses the callables generated in `rayleigh_walker.theory` (through theory.compiled or the
paper modules' generated code); no formula of the paper is typed a second time.

May import: `methods/` imports theory.machinery and theory.compiled and itself; `studies/` imports anything
in theory/ and numerics/. Never derivations/.

Conventions: dimensionless units of Eq. (3) (time in 1/omega, lengths in V_0/omega); Floquet
exponents mu = log(rho)/pi with Im mu in (-1, 1]; multipliers carried as (log|rho|, arg rho);
frequencies of x(t) positive, in units of the orbital angular frequency.
"""
