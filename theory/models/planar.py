"""The model type: a planar walker x'' = a(x, v; parameters), given as SymPy expressions.

A `PlanarModel` is data: its position and velocity symbols, the two components of the acceleration,
and its parameters with default values. A model may also carry one constant delay (the position at
t - delay enters a, as in the one-bounce model), or a memory term, a continuum of delays:

    x'' = a(x, v) + integral_0^oo b(x, v, x(t - sigma); sigma) w(sigma) d sigma

(`memory` = b, `lagged` = the symbols of x(t - sigma), `lag` = sigma, `weight` = w, as in the
path-memory model of Oza et al.), and printed forms of the paper to compare with (only the paper's
model has them). Every pipeline step (`symmetry`, `circular`, `linearize`,
`corotating`, `hill`, `tones`, `energy`) is a function of a model and never asks which one it is.

Conventions: the model's own units; sense +1 is counter-clockwise. Strings are never sympified: a
model is built from SymPy objects in Python (`load_model` imports such a file).
"""
from __future__ import annotations

import importlib.util
import math
import numbers
import os
from dataclasses import dataclass, field, fields
from typing import Mapping

import sympy as sp

from rayleigh_walker.theory.machinery.evaluate import modules_for
from rayleigh_walker.theory.machinery.validation import ModelError, ParameterError


def _is_symbol(s) -> bool:
    return isinstance(s, sp.Symbol)


def _expr(name: str, e) -> sp.Expr:
    if isinstance(e, str):
        raise ModelError(f"{name}={e!r} is a string; allowed: a SymPy expression (strings are never sympified)")
    if isinstance(e, bool) or not isinstance(e, (sp.Basic, numbers.Number)):
        raise ModelError(f"{name}={e!r}: allowed: a SymPy expression")
    return sp.sympify(e)


@dataclass(frozen=True, eq=False)
class PlanarModel:
    """x'' = a(x, v; parameters) in the plane. See the module docstring.

    Models compare (and hash) by identity: the pipeline caches its steps per model object."""

    name: str
    position: tuple
    velocity: tuple
    acceleration: tuple
    parameters: Mapping = field(default_factory=dict)
    description: str = ""
    units: str = "the model's own units"
    delayed: tuple | None = None         # symbols of the position at t - delay, if a depends on it
    delay: sp.Expr | None = None         # the delay (a parameter symbol or expression)
    potential: sp.Expr | None = None     # U(x, y) of the conservative part, if the model names it
    paper_forms: Mapping = field(default_factory=dict)   # label -> printed form (the paper's model only)
    mode_names: Mapping = field(default_factory=dict)    # generic mode label -> the paper's name
    latex_names: Mapping = field(default_factory=dict)
    search: Mapping = field(default_factory=dict)        # {"radius": (lo, hi), "speed": (lo, hi)} for orbits
    scales: Mapping = field(default_factory=dict)        # {"length": ..., "time": ...}: the units in SI symbols
    memory: tuple | None = None          # b = (b_x, b_y): the memory integrand, if the model has a memory term
    lagged: tuple | None = None          # symbols of the position x(t - sigma) inside b
    lag: sp.Symbol | None = None         # sigma, the lag integrated over [0, oo)
    weight: sp.Expr | None = None        # w(sigma), the memory weight (an expression in sigma and the parameters)

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise ModelError(f"name={self.name!r}: allowed: a non-empty string")
        for what in ("position", "velocity"):
            pair = tuple(getattr(self, what))
            if len(pair) != 2 or not all(_is_symbol(s) for s in pair) or pair[0] == pair[1]:
                raise ModelError(f"{what}={getattr(self, what)!r}: allowed: two distinct SymPy symbols")
            object.__setattr__(self, what, pair)
        acc = tuple(self.acceleration)
        if len(acc) != 2:
            raise ModelError(f"acceleration has {len(acc)} components; allowed: two (a_x, a_y)")
        acc = tuple(_expr(f"acceleration[{i}]", a) for i, a in enumerate(acc))
        object.__setattr__(self, "acceleration", acc)
        pars = {}
        for k, v in dict(self.parameters).items():
            if not _is_symbol(k):
                raise ModelError(f"parameter {k!r}: allowed: a SymPy symbol as key")
            if isinstance(v, bool) or not isinstance(v, (numbers.Real, sp.Number)) or not math.isfinite(float(v)):
                raise ModelError(f"parameter {k}={v!r}: allowed: a finite real default value")
            pars[k] = sp.nsimplify(v) if isinstance(v, (int, sp.Integer, sp.Rational)) else v
        object.__setattr__(self, "parameters", pars)
        if (self.delayed is None) != (self.delay is None):
            raise ModelError("delayed and delay go together: give both or neither")
        if self.delayed is not None:
            d = tuple(self.delayed)
            if len(d) != 2 or not all(_is_symbol(s) for s in d):
                raise ModelError(f"delayed={self.delayed!r}: allowed: two SymPy symbols")
            object.__setattr__(self, "delayed", d)
            object.__setattr__(self, "delay", _expr("delay", self.delay))
        if self.potential is not None:
            object.__setattr__(self, "potential", _expr("potential", self.potential))
        given = [f for f in ("memory", "lagged", "lag", "weight") if getattr(self, f) is not None]
        if given and len(given) != 4:
            raise ModelError(f"memory term: {', '.join(given)} given; allowed: memory, lagged, lag and weight together")
        if given and self.delayed is not None:
            raise ModelError("a model has a delay or a memory term, not both")
        if given:
            b = tuple(self.memory)
            if len(b) != 2:
                raise ModelError(f"memory has {len(b)} components; allowed: two (b_x, b_y)")
            object.__setattr__(self, "memory", tuple(_expr(f"memory[{i}]", e) for i, e in enumerate(b)))
            lg = tuple(self.lagged)
            if len(lg) != 2 or not all(_is_symbol(s) for s in lg):
                raise ModelError(f"lagged={self.lagged!r}: allowed: two SymPy symbols")
            object.__setattr__(self, "lagged", lg)
            if not _is_symbol(self.lag):
                raise ModelError(f"lag={self.lag!r}: allowed: a SymPy symbol")
            object.__setattr__(self, "weight", _expr("weight", self.weight))
        lag = {self.lag} if given else set()
        allowed = set(self.state) | set(pars) | set(self.delayed or ())
        used = set(self.position) | set(self.velocity) | set(pars) | set(self.delayed or ()) | set(self.lagged or ()) | lag
        if len(used) != len(self.state) + len(pars) + len(self.delayed or ()) + len(self.lagged or ()) + len(lag):
            raise ModelError("position, velocity, delayed, lagged, lag and parameter symbols must all be distinct")
        for i, a in enumerate(acc):
            extra = sorted(map(str, a.free_symbols - allowed))
            if extra:
                raise ModelError(f"acceleration[{i}] uses {', '.join(extra)}, which is neither the position, the "
                                 f"velocity nor a parameter; allowed: {', '.join(map(str, sorted(allowed, key=str)))}")
        if self.delay is not None and self.delay.free_symbols - set(pars):
            raise ModelError(f"delay={self.delay}: allowed: an expression in the parameters")
        if given:
            inner = allowed | set(self.lagged) | lag
            for i, b in enumerate(self.memory):
                extra = sorted(map(str, b.free_symbols - inner))
                if extra:
                    raise ModelError(f"memory[{i}] uses {', '.join(extra)}; allowed: "
                                     f"{', '.join(map(str, sorted(inner, key=str)))}")
            extra = sorted(map(str, self.weight.free_symbols - set(pars) - lag))
            if extra:
                raise ModelError(f"weight uses {', '.join(extra)}; allowed: the lag {self.lag} and the parameters")

    # --- the state and the equation ---------------------------------------------------------------
    @property
    def state(self) -> tuple:
        """(x, y, v_x, v_y): the order of every state vector of the pipeline."""
        return self.position + self.velocity

    @property
    def symbols(self) -> tuple:
        """The parameter symbols, in the order of the defaults."""
        return tuple(self.parameters)

    @property
    def has_delay(self) -> bool:
        return self.delayed is not None

    @property
    def has_memory(self) -> bool:
        return self.memory is not None

    def rhs(self) -> sp.Matrix:
        """d/dt (x, y, v_x, v_y) = (v_x, v_y, a_x, a_y) (a memory model: the local part of a)."""
        return sp.Matrix([*self.velocity, *self.acceleration])

    def total_acceleration(self) -> sp.Matrix:
        """a, with a memory model's term as an unevaluated Integral over the lag."""
        a = sp.Matrix(self.acceleration)
        if self.has_memory:
            a += sp.Matrix([sp.Integral(b * self.weight, (self.lag, 0, sp.oo)) for b in self.memory])
        return a

    def equation(self) -> sp.Eq:
        """The equation of motion as an Eq of 2-vectors, for display."""
        return sp.Eq(sp.Matrix([sp.Symbol(f"{p}''") for p in self.position]), self.total_acceleration(),
                     evaluate=False)

    def latex(self) -> str:
        names = dict(self.latex_names)
        lhs = r"\begin{pmatrix}\ddot{%s}\\ \ddot{%s}\end{pmatrix}" % tuple(
            sp.latex(p, symbol_names=names) for p in self.position)
        rhs = sp.latex(self.total_acceleration(), symbol_names=names)
        return f"{lhs} = {rhs}"

    def _repr_latex_(self) -> str:
        return f"$\\displaystyle {self.latex()}$"

    # --- parameter values --------------------------------------------------------------------------
    def parameter(self, name: str) -> sp.Symbol:
        for s in self.parameters:
            if s.name == name:
                return s
        raise ParameterError(f"{name}: not a parameter of model {self.name!r}; allowed: "
                             f"{', '.join(s.name for s in self.parameters) or 'none'}")

    def values(self, **given) -> dict:
        """{symbol: float} of every parameter: the defaults, with `given` (by name) replacing some.

        Each given value must be a finite real number, positive where the symbol is declared positive."""
        out = {s: float(v) for s, v in self.parameters.items()}
        for name, v in given.items():
            s = self.parameter(name)
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(float(v)):
                raise ParameterError(f"{name}={v!r}: not a finite number; allowed: a finite real number")
            if s.is_positive and not v > 0:
                raise ParameterError(f"{name}={v!r}: allowed: a number > 0 (declared positive)")
            if s.is_nonnegative and not v >= 0:
                raise ParameterError(f"{name}={v!r}: allowed: a number >= 0 (declared nonnegative)")
            out[s] = float(v)
        return out

    def rhs_spec(self, backend: str = "numpy") -> tuple:
        """(args, exprs, modules, cse) of the right-hand side f(x, y, v_x, v_y, [x_d, y_d,] *parameters) -> 4
        derivatives: the recipe that lambdified_rhs and theory.compiled generate."""
        args = self.state + (self.delayed or ()) + self.symbols
        return args, list(self.rhs()), modules_for(backend), True

    def lambdified_rhs(self, backend: str = "numpy"):
        """f(x, y, v_x, v_y, [x_d, y_d,] *parameters) -> 4 derivatives (generated code, uncached)."""
        args, exprs, mods, cse = self.rhs_spec(backend)
        return sp.lambdify(args, exprs, modules=mods, cse=cse)

    def fingerprint(self) -> str:
        """The model's content as text: every field, SymPy objects by srepr. Equal content, equal text; it keys
        the generated code of a model given as an object (theory.compiled.of_model)."""
        def text(v):
            if isinstance(v, sp.Basic):
                return sp.srepr(v)
            if isinstance(v, (tuple, list)):
                return "(" + ",".join(text(e) for e in v) + ")"
            if isinstance(v, Mapping):
                return "{" + ",".join(f"{text(k)}:{text(e)}" for k, e in sorted(v.items(), key=lambda kv: str(kv[0]))) + "}"
            return repr(v)
        return ";".join(f"{f.name}={text(getattr(self, f.name))}" for f in fields(self))


def load_model(path: str) -> PlanarModel:
    """Import a user's model file and return its `MODEL` (a PlanarModel). ModelError otherwise, in one line."""
    if not isinstance(path, (str, os.PathLike)) or not os.path.isfile(path):
        raise ModelError(f"model file {path!r}: not a file")
    name = "rayleigh_walker_user_model_" + os.path.splitext(os.path.basename(path))[0].replace("-", "_")
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ModelError(f"model file {path!r}: not a Python file")
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except ModelError as err:
        raise ModelError(f"model file {path!r}: {err}") from None
    except Exception as err:                       # the user's file failed: say where, in one line
        raise ModelError(f"model file {path!r} failed to import: {type(err).__name__}: {err}") from None
    model = getattr(module, "MODEL", None)
    if model is None:
        raise ModelError(f"model file {path!r} defines no MODEL; allowed: a file that sets MODEL = PlanarModel(...)")
    if not isinstance(model, PlanarModel):
        raise ModelError(f"model file {path!r}: MODEL is a {type(model).__name__}; allowed: a PlanarModel")
    return model
