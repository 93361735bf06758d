"""The model type and the built-in models.

* `planar`: the model type, `PlanarModel` (a planar walker given as SymPy expressions), and `load_model`
  for a user's model file.
* `builtin/`: one file per built-in model, each defining MODEL (a PlanarModel). Its name is the file's
  name with '-' for '_' (`builtin/rotating_bath.py` is 'rotating-bath'); files starting with '_' are
  shared helpers. A new built-in model is a new file there and nothing else.

This module finds the names without importing a model (no SymPy): `names()`, `BUILTIN`, `get(name)`,
`source(name)` (the file, whose content keys the generated code, theory.compiled).

May import: `planar` may import theory.machinery only; `builtin/` may import theory.machinery, theory.steps,
theory.paper and `planar`. Nothing below (machinery, steps, paper) imports this folder's `get`.
"""
from __future__ import annotations

from importlib import import_module
from pathlib import Path

from rayleigh_walker.theory.machinery.validation import ModelError

_FOLDER = Path(__file__).resolve().parent / "builtin"

#: model name -> module of builtin/, found from the files (sorted by name)
BUILTIN = {p.stem.replace("_", "-"): p.stem for p in sorted(_FOLDER.glob("*.py")) if not p.stem.startswith("_")}


def names() -> tuple:
    return tuple(BUILTIN)


def _check(name: str) -> str:
    if name not in BUILTIN:
        raise ModelError(f"model {name!r}: not a built-in model; allowed: {', '.join(BUILTIN)}")
    return BUILTIN[name]


def source(name: str) -> Path:
    """The file of the built-in model `name`."""
    return _FOLDER / f"{_check(name)}.py"


def get(name: str):
    """The built-in model `name`; ModelError (one line) for an unknown name."""
    return import_module(f"{__name__}.builtin.{_check(name)}").MODEL
