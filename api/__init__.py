"""rayleigh-walker: a model in, the whole analysis out, for rotation-equivariant planar walkers.

    from rayleigh_walker import PlanarModel, analyze, load_model, models, periodic
    result = analyze(models.get("rayleigh"), Gamma=25.5)     # or analyze(load_model("my_model.py"), c=0.5)
    result.as_json(); result.summary(); result                # the last displays as LaTeX in a notebook
    oval = periodic(models.get("path-memory"), "orbit:1", Me=19)   # a relative periodic orbit: oval.period, .plot()

Everything is imported on first use, so that `import rayleigh_walker.<part>` (the CLI) stays light.
"""
from __future__ import annotations

from importlib import import_module

__version__ = "0.2.0"

_EXPORTS = {
    "PlanarModel": ("rayleigh_walker.theory.models.planar", "PlanarModel"),
    "ModelError": ("rayleigh_walker.theory.models.planar", "ModelError"),
    "load_model": ("rayleigh_walker.theory.models.planar", "load_model"),
    "models": ("rayleigh_walker.theory.models", None),
    "analyze": ("rayleigh_walker.derivations.analysis", "analyze"),
    "Analysis": ("rayleigh_walker.derivations.analysis", "Analysis"),
    "periodic": ("rayleigh_walker.derivations.periodic", "periodic"),
    "Periodic": ("rayleigh_walker.derivations.periodic", "Periodic"),
    "continue_family": ("rayleigh_walker.derivations.periodic", "continue_family"),
    "PeriodicFamily": ("rayleigh_walker.derivations.periodic", "PeriodicFamily"),
}
__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'rayleigh_walker' has no attribute {name!r}")
    module, attr = _EXPORTS[name]
    value = import_module(module) if attr is None else getattr(import_module(module), attr)
    globals()[name] = value
    return value


def __dir__():
    return __all__
