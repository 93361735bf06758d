"""The built-in models: one file each, every one a `PlanarModel` named MODEL.

A new model is a new file here and one line in BUILTIN; no other code changes.
"""
from __future__ import annotations

from importlib import import_module

from ..validation import ModelError

#: model name -> module of this folder
BUILTIN = {
    "rayleigh": "rayleigh",
    "rotating-bath": "rotating_bath",
    "bessel-friction": "bessel_friction",
    "memory-friction": "memory_friction",
    "one-bounce": "one_bounce",
    "path-memory": "path_memory",
}


def names() -> tuple:
    return tuple(BUILTIN)


def get(name: str):
    """The built-in model `name`; ModelError (one line) for an unknown name."""
    if name not in BUILTIN:
        raise ModelError(f"model {name!r}: not a built-in model; allowed: {', '.join(BUILTIN)}")
    return import_module(f"{__name__}.{BUILTIN[name]}").MODEL
