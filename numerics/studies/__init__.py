"""Studies of one model each (the paper's Rayleigh model, the one-bounce model, the path memory, ...).

May import: anything in theory/, numerics.methods and this folder; never derivations/.
"""
