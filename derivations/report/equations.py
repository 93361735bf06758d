"""Every derived equation of the toolkit, the independent derivations computed beside the rest.

`all_equations(executor)` derives theory.registry.INDEPENDENT (which need nothing of the linearisation
chain) with numerics.methods.parallel.ahead, on a second core or the executor the CLI set, while this process
derives the chain; executor=None derives everything here. The results are the same objects either way
(pickled back), in the order of theory.registry.DERIVATIONS.
"""
from __future__ import annotations

from rayleigh_walker.numerics.methods import parallel
from rayleigh_walker.theory import registry


def all_equations(executor=parallel.DEFAULT) -> list:
    if executor is None:
        return registry.all_results()
    side = parallel.ahead(registry.derive_many, registry.INDEPENDENT, executor)
    try:
        got = registry.derive_many([n for n in registry.DERIVATIONS if n not in registry.INDEPENDENT])
        got.update(side.result()[0])
    except BaseException:
        side.cancel()
        raise
    return registry.merge(got)
