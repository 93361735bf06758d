"""Derived results and their provenance.

A derivation is a chain of small pure steps. `Trace` records each step (its kind, a one-line
description and the expression it produced); `Derived` is the frozen result: the SymPy `Eq`,
its stable label, its paper reference, the recorded steps, and the comparison with the paper's
printed form. `derive --steps` prints exactly these recorded steps; nothing is re-typed.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import re

import sympy as sp

from rayleigh_walker.theory.machinery.symbols import LATEX_NAMES

STEP_KINDS = ("premise", "substitute", "expand", "series", "collect", "identify", "solve",
              "differentiate", "integrate", "divide", "simplify", "compare", "linearise", "project", "check")


@dataclass(frozen=True)
class Step:
    """One transformation of a derivation: its kind, what was done, the expression it gave."""

    kind: str
    description: str
    expr: sp.Basic

    def __post_init__(self):
        if self.kind not in STEP_KINDS:
            raise ValueError(f"step kind {self.kind!r} is not one of {STEP_KINDS}")

    def latex(self) -> str:
        """LaTeX of the step's expression in the paper's notation (the documentation's derivations page)."""
        return sp.latex(self.expr, symbol_names=LATEX_NAMES)


@dataclass(frozen=True)
class Comparison:
    """The derived result next to the paper's printed form."""

    paper_form: sp.Basic
    agrees: bool
    detail: str
    relation: str = ""      # a substitution that maps the derived form onto the printed one, if found

    def latex(self) -> str:
        """LaTeX of the paper's printed form."""
        return sp.latex(self.paper_form, symbol_names=LATEX_NAMES)


@dataclass(frozen=True)
class Derived:
    """A derived equation with its provenance."""

    label: str
    paper: str
    equation: sp.Basic
    steps: tuple[Step, ...]
    comparison: Comparison | None = None
    premises: tuple[str, ...] = ()

    @property
    def lhs(self):
        return self.equation.lhs

    @property
    def rhs(self):
        return self.equation.rhs

    def latex(self) -> str:
        """LaTeX of the equation in the paper's notation."""
        return sp.latex(self.equation, symbol_names=LATEX_NAMES)

    def srepr(self) -> str:
        return sp.srepr(self.equation)

    def _repr_latex_(self) -> str:
        return f"$\\displaystyle {self.latex()}$"

    def lambdified(self, args: Sequence[sp.Symbol], backend: str = "numpy") -> Callable:
        """The right-hand side as a generated callable of `args` (numpy or mpmath back end)."""
        if backend not in ("numpy", "mpmath"):
            raise ValueError(f"backend={backend!r}: allowed are 'numpy' and 'mpmath'")
        return sp.lambdify(tuple(args), self.rhs, modules=backend)

    def render_steps(self) -> str:
        """The derivation as a person would write it: premise, named steps, result, comparison."""
        lines = [f"[{self.label}]  ({self.paper})"]
        for i, s in enumerate(self.steps):
            head = "premise" if s.kind == "premise" else f"{i}. {s.kind}"
            lines.append(f"  {head}: {s.description}")
            lines.append(f"      {show(s.expr)}")
        lines.append(f"  result: {show(self.equation)}")
        if self.comparison is not None:
            verdict = "agrees with" if self.comparison.agrees else "differs from"
            lines.append(f"  paper: {verdict} the printed form {show(self.comparison.paper_form)}")
            lines.append(f"      {self.comparison.detail}")
        return "\n".join(lines)


@dataclass
class Trace:
    """Records a chain of steps; `apply` runs a pure function and logs what it produced."""

    steps: list[Step] = field(default_factory=list)

    def premise(self, description: str, expr):
        self.steps.append(Step("premise", description, expr))
        return expr

    def apply(self, kind: str, description: str, fn: Callable, expr):
        out = fn(expr)
        if out is None:
            raise ValueError(f"step {kind!r} ({description}) returned nothing")
        self.steps.append(Step(kind, description, out))
        return out

    def record(self, kind: str, description: str, expr):
        self.steps.append(Step(kind, description, expr))
        return expr

    def done(self, label, paper, equation, comparison=None, premises=()) -> Derived:
        return Derived(label, paper, equation, tuple(self.steps), comparison, tuple(premises))


_PRIMES = [(re.compile(r"Derivative\((\w+)\((\w+)\), \(\2, 2\)\)"), r"\1''"),
           (re.compile(r"Derivative\((\w+)\((\w+)\), \2\)"), r"\1'"),
           (re.compile(r"\b([xyXY](?:_1)?)\((t|tau)\)"), r"\1")]


def show(expr) -> str:
    """Compact one-line text of an expression: rows of a matrix equation joined by ';', primes for d/dt."""
    if isinstance(expr, sp.Eq) and isinstance(expr.lhs, sp.MatrixBase):
        text = "; ".join(f"{sp.sstr(a)} = {sp.sstr(b)}" for a, b in zip(expr.lhs, expr.rhs))
    elif isinstance(expr, sp.Eq) and isinstance(expr.rhs, sp.MatrixBase):
        text = f"{sp.sstr(expr.lhs)} = {sp.sstr(expr.rhs.tolist())}"
    elif isinstance(expr, sp.Eq):
        text = f"{sp.sstr(expr.lhs)} = {sp.sstr(expr.rhs)}"
    elif isinstance(expr, sp.MatrixBase):
        text = sp.sstr(expr.tolist())
    else:
        text = sp.sstr(expr)
    for pat, rep in _PRIMES:
        text = pat.sub(rep, text)
    return text


def is_zero(expr) -> bool:
    """Decide expr == 0 by expansion first, simplification only on what is left."""
    e = sp.expand(expr)
    if e == 0:
        return True
    return sp.simplify(e) == 0


def compare(derived_expr, paper_expr, note_agree="identical after simplification") -> Comparison:
    """Compare a derived expression (or Eq) with the paper's printed one; state the ratio if not equal."""
    d = derived_expr.rhs - derived_expr.lhs if isinstance(derived_expr, sp.Eq) else derived_expr
    p = paper_expr.rhs - paper_expr.lhs if isinstance(paper_expr, sp.Eq) else paper_expr
    if is_zero(d - p):
        return Comparison(paper_expr, True, note_agree)
    ratio = sp.simplify(d / p) if p != 0 else sp.nan
    return Comparison(paper_expr, False, f"derived minus printed = {sp.sstr(sp.simplify(d - p))}; ratio = {sp.sstr(ratio)}")
