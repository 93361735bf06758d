"""Symbolic derivations of the paper's equations (SymPy only; never imports numerics).

Each module derives one concept from its premises and returns frozen `Derived` results that
carry their provenance (the chain of named steps), their label and paper reference, their own
LaTeX, and generated numeric callables.
"""
