"""All derivations of the toolkit, in the order of the paper, grouped by derivation name."""
from __future__ import annotations

from importlib import import_module

from .derived import Derived

#: derivation name -> theory module (each has derive() -> {label: Derived})
DERIVATIONS = {
    "model": "model",
    "appendix": "propulsion",
    "energy": "energy",
    "orbits": "orbits",
    "linearization": "linearization",
    "floquet": "floquet",
    "tones": "tones",
}


def register(name: str, module: str) -> None:
    DERIVATIONS[name] = module


def derive(name: str) -> list[Derived]:
    if name not in DERIVATIONS:
        raise KeyError(name)
    mod = import_module(f"{__package__}.{DERIVATIONS[name]}")
    return list(mod.derive().values())


def all_results() -> list[Derived]:
    out, seen = [], set()
    for name in DERIVATIONS:
        for d in derive(name):
            if d.label not in seen:
                seen.add(d.label)
                out.append(d)
    return out
