"""Derivation script: `python -m rayleigh_walker.derivations.onebounce` prints the 'one-bounce' derivation step by step."""
import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main(["derive", "one-bounce", "--steps"]))
