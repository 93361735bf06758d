"""The verdict policy of the claims ledger. Every claim's verdict comes from `verdict()` below.

1. Parts. A claim is made of one or more named parts. A part is either
   * numerical: it holds when |toolkit value - paper value| <= tolerance. The tolerance is the
     uncertainty the paper states for that value; where the paper states none, half a unit in the
     last digit it printed (1.75 -> 0.005; `theory.paper.printed.Printed`). A claim's entry may name another
     tolerance, and then it must give the reason (`Tolerance.named`); or
   * exact: a derived form equals the printed one, or a derived statement holds for every parameter
     (symbolic), so it holds or it does not.
2. Verdict from the parts. Every part holds: **reproduced**. No part holds: **not reproduced**. Some
   hold and some do not: **partly reproduced**, and the report lists which hold and which fail.
3. Checks. Each claim carries independent numerical checks of the toolkit's own numbers (an ODE,
   a monodromy, a quadrature against the derived value). If any check fails, the verdict is
   **check failed**, whatever the parts said: the toolkit cannot vouch for its number. `reproduce`
   still writes the whole report, then exits 1. A refuted claim ("not reproduced") is a finding and
   exits 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Iterable

from rayleigh_walker.theory.paper.printed import Printed

REPRODUCED, PARTLY, NOT_REPRODUCED, CHECK_FAILED = ("reproduced", "partly reproduced", "not reproduced",
                                                    "check failed")
VERDICTS = (REPRODUCED, PARTLY, NOT_REPRODUCED, CHECK_FAILED)

#: one paragraph for the report's header
POLICY = ("Verdict policy (derivations/verdicts.py). A claim has named parts. A numerical part holds when the "
          "toolkit's value is within the uncertainty the paper states, or, where it states none, within half a "
          "unit in the last printed digit, unless the claim names another tolerance with its reason. An exact "
          "part holds when the derived form equals the printed one. All parts hold: reproduced; none: not "
          "reproduced; some: partly reproduced (the parts are listed). A failed independent numerical check "
          "gives 'check failed' whatever the parts say, and makes `reproduce` exit 1.")


@dataclass(frozen=True)
class Tolerance:
    """An absolute tolerance and why it is the right one."""

    value: float
    reason: str

    def __post_init__(self):
        if not (math.isfinite(self.value) and self.value >= 0):
            raise ValueError(f"tolerance={self.value!r}: allowed: a finite number >= 0")
        if not self.reason:
            raise ValueError("a tolerance needs its reason")

    @classmethod
    def printed(cls, p: Printed) -> "Tolerance":
        """The paper's stated uncertainty, else half a unit in its last printed digit (SI)."""
        return cls(p.tolerance * p.scale, p.tolerance_reason)

    @classmethod
    def named(cls, value: float, reason: str) -> "Tolerance":
        """A tolerance the claim's entry names, with its reason."""
        return cls(float(value), reason)


@dataclass(frozen=True)
class Part:
    """One named part of a claim: numerical (toolkit, paper, tolerance) or exact (paper is None)."""

    name: str
    holds: bool
    toolkit: float | None = None
    paper: float | None = None
    tolerance: Tolerance | None = None
    detail: str = ""

    @property
    def numerical(self) -> bool:
        return self.tolerance is not None

    def with_paper(self, paper_value: float) -> "Part":
        """The same part judged against another paper value (the policy's boundary tests use this)."""
        if not self.numerical:
            raise ValueError(f"part {self.name!r} is exact: it has no paper value to move")
        return numeric(self.name, self.toolkit, paper_value, self.tolerance, self.detail)

    def as_json(self) -> dict:
        return {"name": self.name, "holds": self.holds, "toolkit": self.toolkit, "paper": self.paper,
                "tolerance": None if self.tolerance is None else self.tolerance.value,
                "tolerance_reason": None if self.tolerance is None else self.tolerance.reason,
                "detail": self.detail}

    @classmethod
    def from_json(cls, d: dict) -> "Part":
        tol = None if d["tolerance"] is None else Tolerance(d["tolerance"], d["tolerance_reason"])
        return cls(d["name"], d["holds"], d["toolkit"], d["paper"], tol, d.get("detail", ""))


def agrees(toolkit: float, paper: float, tolerance: Tolerance) -> bool:
    """|toolkit - paper| <= tolerance (a non-finite toolkit value never agrees)."""
    return bool(math.isfinite(toolkit) and abs(toolkit - paper) <= tolerance.value)


def numeric(name: str, toolkit: float, paper: float, tolerance: Tolerance, detail: str = "") -> Part:
    """A numerical part: holds when the toolkit's value is within the tolerance of the paper's."""
    toolkit, paper = float(toolkit), float(paper)
    return Part(name, agrees(toolkit, paper, tolerance), toolkit, paper, tolerance, detail)


def against(name: str, toolkit: float, printed: Printed, tolerance: Tolerance | None = None,
            detail: str = "") -> Part:
    """A numerical part against a printed value (SI), with its own tolerance unless one is named."""
    return numeric(name, toolkit, printed.si, tolerance or Tolerance.printed(printed), detail)


def exact(name: str, holds: bool, detail: str = "") -> Part:
    """An exact part: a derived form or statement that holds or does not."""
    return Part(name, bool(holds), detail=detail)


@dataclass(frozen=True)
class Check:
    """An independent numerical check of the toolkit's own number: passes when |measured| <= tolerance."""

    description: str
    measured: float
    tolerance: float

    @property
    def passed(self) -> bool:
        return bool(math.isfinite(self.measured) and abs(self.measured) <= self.tolerance)

    def as_json(self) -> dict:
        return {"description": self.description, "measured": float(self.measured), "tolerance": float(self.tolerance),
                "passed": self.passed}

    @classmethod
    def from_json(cls, d: dict) -> "Check":
        return cls(d["description"], d["measured"], d["tolerance"])

    def failed(self) -> "Check":
        """This check as if it had failed (tests force failures with it)."""
        return replace(self, measured=float("inf"))


def verdict(parts: Iterable[Part], checks: Iterable[Check] = ()) -> str:
    """The policy: check failed > reproduced (all parts) > not reproduced (none) > partly reproduced."""
    parts, checks = tuple(parts), tuple(checks)
    if not parts:
        raise ValueError("a claim needs at least one part")
    if any(not c.passed for c in checks):
        return CHECK_FAILED
    held = sum(p.holds for p in parts)
    if held == len(parts):
        return REPRODUCED
    return NOT_REPRODUCED if held == 0 else PARTLY


def exit_status(verdicts: Iterable[str]) -> int:
    """1 when any check failed (the toolkit cannot vouch for a number), else 0 (refutations are findings)."""
    return 1 if CHECK_FAILED in set(verdicts) else 0


def describe_parts(parts: Iterable[Part]) -> str:
    """'holds: a, b; fails: c' for the report."""
    parts = tuple(parts)
    held = [p.name for p in parts if p.holds]
    failed = [p.name for p in parts if not p.holds]
    return f"holds: {', '.join(held) or 'none'}; fails: {', '.join(failed) or 'none'}"
