"""Derivation script: `python -m rayleigh_walker.derivations.tones` prints the 'tones' derivation step by step."""
import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main(["derive", "tones", "--steps"]))
