"""The claims ledger: each quantitative statement of the paper, one entry, and the one verdict policy.

Holds `verdicts` (the policy), `claims` (the entry type and registry) and one module of entries per part of
the paper (foundation, stability, transients, spectra, onebounce, friction, pathmemory).

May import: `rayleigh_walker.theory`, `rayleigh_walker.numerics` and this folder; never the CLI, the report
or the figures (`derivations.report`, `derivations.cli`), which use them.
"""
from __future__ import annotations


def load() -> dict:
    """Every claim, {id: Claim}, in the order of the paper: each ledger module registers its entries on import."""
    from rayleigh_walker.derivations.ledger import foundation  # noqa: F401  (the order of these imports is the
    from rayleigh_walker.derivations.ledger import stability  # noqa: F401   order of the claims in the report)
    from rayleigh_walker.derivations.ledger import transients  # noqa: F401
    from rayleigh_walker.derivations.ledger import spectra  # noqa: F401
    from rayleigh_walker.derivations.ledger import onebounce  # noqa: F401
    from rayleigh_walker.derivations.ledger import friction  # noqa: F401
    from rayleigh_walker.derivations.ledger import pathmemory  # noqa: F401
    from rayleigh_walker.derivations.ledger.claims import CLAIMS
    return CLAIMS


def load_beyond() -> dict:
    """Every finding beyond the seed paper, {id: () -> [finding]}: results on questions the paper does not address
    (report.json's "beyond_the_paper", findings.md's last section); no verdicts."""
    from rayleigh_walker.derivations.ledger import pathmemory
    return {"rotating-bath-low-memory-radius": pathmemory.beyond}
