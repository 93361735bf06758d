"""Derivation script: `python -m rayleigh_walker.derivations.scripts.floquet` prints the 'floquet' derivation step by step."""
import sys

from rayleigh_walker.derivations.cli import main

if __name__ == "__main__":
    sys.exit(main(["derive", "floquet", "--steps"]))
