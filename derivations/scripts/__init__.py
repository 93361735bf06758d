"""Derivation scripts: `python -m rayleigh_walker.derivations.scripts.NAME` prints one derivation step by
step (the CLI's `derive NAME --steps`)."""
