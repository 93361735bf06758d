"""The claims ledger: each quantitative statement of the paper, one entry.

An entry is a function decorated with `@claim(...)`, in one of the ledger modules listed in
LEDGERS; it returns an `Outcome`: the toolkit's derived value, an independent numerical check
with its tolerance, and a verdict with a one-line reason. Adding a claim is one entry.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import import_module
from typing import Callable

VERDICTS = ("reproduced", "partly reproduced", "not reproduced")
LEDGERS = ("ledger_foundation", "ledger_stability", "ledger_transients", "ledger_spectra", "ledger_onebounce")


@dataclass(frozen=True)
class Check:
    """An independent numerical check: what was measured, against what tolerance."""

    description: str
    measured: float
    tolerance: float

    @property
    def passed(self) -> bool:
        return math.isfinite(self.measured) and abs(self.measured) <= self.tolerance


@dataclass(frozen=True)
class Outcome:
    toolkit_value: float | None
    verdict: str
    reason: str
    check: Check | None = None

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict {self.verdict!r} is not one of {VERDICTS}")


@dataclass(frozen=True)
class Claim:
    id: str
    where: str
    paper: str
    paper_value: float | None
    run: Callable[[], Outcome]


CLAIMS: dict[str, Claim] = {}


def claim(id: str, where: str, paper: str, paper_value: float | None = None):
    """Register a ledger entry."""
    def deco(fn):
        if id in CLAIMS:
            raise ValueError(f"claim {id!r} registered twice")
        CLAIMS[id] = Claim(id, where, paper, paper_value, fn)
        return fn
    return deco


def load() -> dict[str, Claim]:
    for mod in LEDGERS:
        import_module(f"{__package__}.{mod}")
    return CLAIMS


def relative(a: float, b: float) -> float:
    return abs(a - b) / abs(b) if b != 0 else abs(a)


def verdict_by_agreement(rel_diff: float, tol_reproduced: float, check: Check | None) -> str:
    """'reproduced' when the toolkit's value is within tol of the paper's and the check passes."""
    if check is not None and not check.passed:
        return "not reproduced"
    return "reproduced" if rel_diff <= tol_reproduced else "not reproduced"


def evaluate(c: Claim) -> dict:
    """Run one claim; a failing independent check downgrades 'reproduced' to 'partly reproduced'."""
    out = c.run()
    verdict = out.verdict
    detail = out.reason
    if out.check is not None:
        chk = out.check
        detail += (f" | check: {chk.description}: {chk.measured:.3g} (tolerance {chk.tolerance:.1g}, "
                   f"{'passed' if chk.passed else 'FAILED'})")
        if not chk.passed and verdict == "reproduced":
            verdict = "partly reproduced"
    return {"id": c.id, "where": c.where, "paper": c.paper,
            "paper_value": None if c.paper_value is None else float(c.paper_value),
            "toolkit_value": None if out.toolkit_value is None else float(out.toolkit_value),
            "verdict": verdict, "detail": detail,
            "check": None if out.check is None else {"description": out.check.description,
                                                     "measured": float(out.check.measured),
                                                     "tolerance": out.check.tolerance,
                                                     "passed": out.check.passed}}
