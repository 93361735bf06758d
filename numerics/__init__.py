"""Numerical twins of the derived results (NumPy/SciPy/mpmath).

Everything here uses the callables generated in `rayleigh_walker.theory` (the right-hand side of
Eq. (3), the matrix A(t), the exact exponents); no formula of the paper is typed a second time.

Conventions: dimensionless units of Eq. (3) (time in 1/omega, lengths in V_0/omega); Floquet
exponents mu = log(rho)/pi with Im mu in (-1, 1]; multipliers carried as (log|rho|, arg rho);
frequencies of x(t) positive, in units of the orbital angular frequency.
"""
