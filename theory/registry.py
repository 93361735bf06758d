"""All derivations of the toolkit, in the order of the paper, grouped by derivation name.

The paper's own derivations (the reduction of Eq. (2), the appendix, the one-bounce model) are functions
of no argument; every pipeline step is a function of a model, run here on the paper's model
(`models.rayleigh`), the same functions `analyze` runs on any model.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:                       # this module stays cheap to import: the CLI lists its names
    from rayleigh_walker.theory.machinery.derived import Derived


def _paper_model():
    from rayleigh_walker.theory.models import get
    return get("rayleigh")


def _on_paper(step):
    """A pipeline step's derive(model), run on the paper's model."""
    return lambda: dict(step.derive(_paper_model()))


def _model():
    from rayleigh_walker.theory.paper import dimensionless
    return dimensionless.derive()


def _appendix():
    from rayleigh_walker.theory.paper import propulsion
    return propulsion.derive()


def _symmetry():
    from rayleigh_walker.theory.steps import symmetry
    return {d.label: d for d in (symmetry.equivariance(_paper_model()), symmetry.chirality(_paper_model()))}


def _energy():
    from rayleigh_walker.theory.steps import energy
    return _on_paper(energy)()


def _orbits():
    from rayleigh_walker.theory.steps import circular
    return _on_paper(circular)()


def _linearization():
    from rayleigh_walker.theory.steps import linearize
    return _on_paper(linearize)()


def _rotating_frame():
    from rayleigh_walker.theory.steps import corotating
    return _on_paper(corotating)()


def _floquet():
    from rayleigh_walker.theory.steps import hill, roots
    return {**hill.derive(_paper_model()), **roots.derive(_paper_model())}


def _tones():
    from rayleigh_walker.theory.paper import reduced
    from rayleigh_walker.theory.steps import tones
    return {**tones.derive(_paper_model()), **reduced.derive()}


def _one_bounce():
    from rayleigh_walker.theory.paper import onebounce
    return onebounce.derive()


def _path_memory():
    from rayleigh_walker.theory.paper import pathmemory
    return pathmemory.derive()


#: derivation name -> function returning {label: Derived}
DERIVATIONS = {
    "model": _model,
    "appendix": _appendix,
    "symmetry": _symmetry,
    "energy": _energy,
    "orbits": _orbits,
    "linearization": _linearization,
    "rotating-frame": _rotating_frame,
    "floquet": _floquet,
    "tones": _tones,
    "one-bounce": _one_bounce,
    "path-memory": _path_memory,
}


def derive(name: str) -> list:
    if name not in DERIVATIONS:
        raise KeyError(name)
    return list(DERIVATIONS[name]().values())


#: derivations that need nothing of the linearisation chain; derivations.report.equations runs them beside the rest.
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
    derivations.report.equations.all_equations runs the INDEPENDENT ones beside it)."""
    return merge(derive_many(DERIVATIONS))
