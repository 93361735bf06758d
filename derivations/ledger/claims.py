"""The claims ledger: each quantitative statement of the paper, one entry.

An entry is a function decorated with `@claim(...)`, in one of the ledger modules of this folder
(`derivations.ledger.load` imports them all). It returns an `Outcome`: the toolkit's value, the claim's named parts (numerical or
exact, `verdicts.Part`), the independent numerical checks, the detail text built from the numbers,
and the named numbers it quotes. The verdict is never chosen by an entry: `evaluate` applies the
one policy of `verdicts`. Adding a claim is one entry, and one line in tests/test_verdicts.py.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Mapping

from rayleigh_walker.theory.paper.printed import Printed

from rayleigh_walker.derivations.ledger import verdicts
from rayleigh_walker.derivations.ledger.verdicts import Check, Part

@dataclass(frozen=True)
class Outcome:
    """What a claim's entry computed. `numbers` are the named values its sentences quote."""

    toolkit_value: float | None
    parts: tuple[Part, ...]
    detail: str
    checks: tuple[Check, ...] = ()
    numbers: Mapping[str, float] = field(default_factory=dict)
    summary: str = ""

    def __post_init__(self):
        if not self.parts:
            raise ValueError("an outcome needs at least one part")
        object.__setattr__(self, "parts", tuple(self.parts))
        object.__setattr__(self, "checks", tuple(self.checks))


@dataclass(frozen=True)
class Claim:
    id: str
    where: str
    paper: str
    paper_value: float | None
    run: Callable[[], Outcome]


CLAIMS: dict[str, Claim] = {}


def claim(id: str, where: str, paper: str, printed: Printed | float | None = None):
    """Register a ledger entry; `printed` is the paper's value (a `Printed`, or a float for a formula)."""
    def deco(fn):
        if id in CLAIMS:
            raise ValueError(f"claim {id!r} registered twice")
        value = printed.si if isinstance(printed, Printed) else printed
        CLAIMS[id] = Claim(id, where, paper, None if value is None else float(value), fn)
        return fn
    return deco


def relative(a: float, b: float) -> float:
    return abs(a - b) / abs(b) if b != 0 else abs(a)


def _float(v):
    return None if v is None else float(v)


def evaluate(c: Claim) -> dict:
    """Run one claim and judge it by the policy (`verdicts.verdict`)."""
    out = c.run()
    verdict = verdicts.verdict(out.parts, out.checks)
    detail = out.detail
    if len(out.parts) > 1:
        detail += f" | parts: {verdicts.describe_parts(out.parts)}"
    for chk in out.checks:
        detail += (f" | check: {chk.description}: {chk.measured:.3g} (tolerance {chk.tolerance:.1g}, "
                   f"{'passed' if chk.passed else 'FAILED'})")
    numbers = {k: float(v) for k, v in out.numbers.items()}
    bad = [k for k, v in numbers.items() if not math.isfinite(v)]
    if bad:
        raise ValueError(f"claim {c.id}: named numbers {bad} are not finite")
    return {"id": c.id, "where": c.where, "paper": c.paper, "paper_value": c.paper_value,
            "toolkit_value": _float(out.toolkit_value), "verdict": verdict, "detail": detail,
            "summary": out.summary, "parts": [p.as_json() for p in out.parts],
            "checks": [chk.as_json() for chk in out.checks], "numbers": numbers}
