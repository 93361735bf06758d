"""All derivations of the toolkit, in the order of the paper, grouped by derivation name.

The paper's own derivations (the reduction of Eq. (2), the appendix, the one-bounce model) are functions
of no argument; every pipeline step is a function of a model, run here on the paper's model
(`models.rayleigh`), the same functions `analyze` runs on any model.
"""
from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING

if TYPE_CHECKING:                       # this module stays cheap to import: the CLI lists its names
    from .derived import Derived


def _paper_model():
    from .models import get
    return get("rayleigh")


def _step(module: str, *extra: str):
    """The step `module`.derive(paper model), then the extra derivations of the paper (modules of no argument)."""
    def run():
        out = dict(import_module(f"{__package__}.{module}").derive(_paper_model()))
        for e in extra:
            out.update(import_module(f"{__package__}.{e}").derive())
        return out
    return run


def _plain(module: str):
    return lambda: import_module(f"{__package__}.{module}").derive()


def _floquet():
    from . import hill, roots
    return {**hill.derive(_paper_model()), **roots.derive(_paper_model())}


#: derivation name -> function returning {label: Derived}
DERIVATIONS = {
    "model": _plain("model"),
    "appendix": _plain("propulsion"),
    "symmetry": lambda: {d.label: d for d in (import_module(f"{__package__}.symmetry").equivariance(_paper_model()),
                                               import_module(f"{__package__}.symmetry").chirality(_paper_model()))},
    "energy": _step("energy"),
    "orbits": _step("circular"),
    "linearization": _step("linearize"),
    "rotating-frame": _step("corotating"),
    "floquet": _floquet,
    "tones": _step("tones", "reduced"),
    "one-bounce": _plain("onebounce"),
    "path-memory": _plain("pathmemory"),
}


def derive(name: str) -> list:
    if name not in DERIVATIONS:
        raise KeyError(name)
    return list(DERIVATIONS[name]().values())


#: derivations that need nothing of the linearisation chain; derivations.equations runs them beside the rest.
#: The path memory alone takes about as long as all the others (8 s of 16 s on one core), so it goes alone.
INDEPENDENT = ("path-memory",)


def derive_many(names) -> dict:
    """{name: derive(name)} for the given names (a module-level function: it can run in another process)."""
    return {n: derive(n) for n in names}


def merge(got: dict) -> list:
    """The results of derive_many over every name, in the order of DERIVATIONS, each label once."""
    out, seen = [], set()
    for name in DERIVATIONS:
        for d in got[name]:
            if d.label not in seen:
                seen.add(d.label)
                out.append(d)
    return out


def all_results() -> list:
    """Every derived result, in the order of DERIVATIONS, each label once (in this process;
    derivations.equations.all_equations runs the INDEPENDENT ones beside it)."""
    return merge(derive_many(DERIVATIONS))
