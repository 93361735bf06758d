"""Symbolic derivations of the paper's equations (SymPy, with numpy and mpmath only as back ends of the
generated lambdas and for numeric checks inside a derivation; never imports numerics/ or derivations/).

Each module derives one concept from its premises and returns frozen `Derived` results that
carry their provenance (the chain of named steps), their label and paper reference, their own
LaTeX, and generated numeric callables.
"""
