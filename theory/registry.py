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
    "one-bounce": "onebounce",
    "rotating-frame": "rotating_check",
}


def register(name: str, module: str) -> None:
    DERIVATIONS[name] = module


def _module(name: str):
    if name not in DERIVATIONS:
        raise KeyError(name)
    return import_module(f"{__package__}.{DERIVATIONS[name]}")


def derive(name: str) -> list[Derived]:
    return list(_module(name).derive().values())


def _cached(name: str) -> bool:
    """True when this process has already derived `name` (its module's derive() is lru-cached)."""
    info = getattr(_module(name).derive, "cache_info", None)
    return info is not None and info().currsize > 0


#: derivations that need nothing of the linearisation chain (model -> linearization -> floquet ->
#: tones -> rotating-frame); all_results() runs them in a second process when there is a second core
INDEPENDENT = ("appendix", "energy", "orbits", "one-bounce")


def _derive_many(names):
    return {n: derive(n) for n in names}


def _side_pool(names):
    """Start the independent derivations in a forked worker; None where that is not possible."""
    import multiprocessing as mp
    import os
    if len(names) == 0 or (os.cpu_count() or 1) < 2 or "fork" not in mp.get_all_start_methods():
        return None, None
    try:
        pool = mp.get_context("fork").Pool(1)
    except OSError:
        return None, None
    return pool, pool.apply_async(_derive_many, (names,))


def all_results(parallel: bool = True) -> list[Derived]:
    """Every derived result, in the order of DERIVATIONS, each label once.

    parallel: derive INDEPENDENT in a forked second process meanwhile (the results are the same
    objects, pickled back; a failure there is raised here), except those this process already
    holds (after the claims ledger, say), which cost nothing here."""
    side = [n for n in DERIVATIONS if n in INDEPENDENT and not _cached(n)] if parallel else []
    pool, job = _side_pool(side)
    if pool is None:
        side = []
    try:
        got = {n: derive(n) for n in DERIVATIONS if n not in side}
        if pool is not None:
            got.update(job.get())
    finally:
        if pool is not None:
            pool.terminate()
            pool.join()
    out, seen = [], set()
    for name in DERIVATIONS:
        for d in got[name]:
            if d.label not in seen:
                seen.add(d.label)
                out.append(d)
    return out
