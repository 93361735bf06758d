"""A model compiled for its numbers: every step's result as generated code and data, cached.

`compiled(key, load)` returns a `CompiledModel`: the symbolic steps' results (the equations as label,
paper reference, LaTeX, srepr and the rendered steps; chirality; notes) as data, and, for each sense of
rotation, the generated callables the numerics need:

* the closed-form orbit branches (parameters -> R, V), or the two balances (R, V, parameters) for the
  root search of numerics.circular;
* the entries of the co-rotating blocks and the characteristic polynomial's coefficients built from them
  (R, Omega, parameters), the matrices A_0, A_d and the delay;
* the inertial A(t) (t, R, Omega, parameters), for the monodromy check;
* the rotating-frame rows of the tone expansion (jets, R, Omega, parameters), for numerics.modeltones.

`load` builds the PlanarModel (it imports SymPy and, for a user's file, executes it); it is called only
when the key is not in the cache (theory.codegen). The key names the model: 'builtin/<name>', or
'file/<SHA-256 of the file>' for a user's model file, so a model seen before needs neither SymPy nor its
file to be executed again.
"""
from __future__ import annotations

import math
import numbers

from rayleigh_walker.theory.machinery.codegen import generate
from rayleigh_walker.theory.machinery.validation import ModelError, ParameterError

SENSES = (1, -1)


def derivations(model):
    """(the Derived results of the symbolic steps for this model, notes on the steps left out)."""
    from rayleigh_walker.theory.steps import circular, corotating, energy, linearize, symmetry
    from rayleigh_walker.theory.machinery.derived import Derived
    notes = []
    out = [symmetry.equivariance(model), symmetry.chirality(model)]
    out += list(circular.derive(model).values())
    for s in ((1, -1) if symmetry.is_chiral(model) else (1,)):
        for d in corotating.derive(model, s).values():
            out.append(d if s == 1 else Derived(f"{d.label} (sense -1)", d.paper, d.equation, d.steps, d.comparison,
                                                d.premises))
    if not model.has_delay:
        polynomial = all(a.is_polynomial(*model.state) for a in model.acceleration)
        if polynomial or linearize._orbit(model, 1):
            try:
                out += list(linearize.derive(model).values())
            except (ModelError, RuntimeError) as err:
                notes.append(f"inertial linearisation: {err}")
        else:
            notes.append("inertial linearisation (Eq. (5), A(t)): not written out (no closed-form orbit at the defaults "
                         "and a non-polynomial force); A(t) is generated for the monodromy check")
        try:
            out += list(energy.derive(model).values())
        except ModelError as err:
            notes.append(f"energy: {err}")
    return out, notes


def _spec(model):
    """The recipe of `compiled`: generated functions and the payload describing them (needs SymPy)."""
    import sympy as sp

    from rayleigh_walker.theory.steps import circular, corotating, linearize, symmetry, tones
    from rayleigh_walker.theory.machinery import symbols as S
    from rayleigh_walker.theory.steps.symmetry import equivariance
    if model.has_memory:
        raise ModelError(f"model {model.name!r} has a memory term: analyze covers ODE and delay models; its orbits and "
                         f"stability: rayleigh-walker orbit --model {model.name} (numerics.pathmemory), its "
                         f"derivations: rayleigh-walker derive {model.name}")
    equivariance(model)                           # a model that is not equivariant is refused here, by name
    equations, notes = derivations(model)
    fns, payload = [], {"name": model.name, "units": model.units, "description": model.description,
                        "latex": model.latex(), "has_delay": model.has_delay,
                        "parameters": [[s.name, float(v), bool(s.is_positive), bool(s.is_nonnegative)]
                                       for s, v in model.parameters.items()],
                        "search": {k: list(v) for k, v in model.search.items()},
                        "chiral": symmetry.is_chiral(model), "notes": notes,
                        "equations": [{"label": d.label, "paper": d.paper, "latex": d.latex(),
                                       "sympy": sp.srepr(d.equation), "steps": d.render_steps()} for d in equations],
                        "senses": {}}

    def add(args, exprs, modules, cse=True):
        fns.append((tuple(args), exprs, modules, cse))
        return len(fns) - 1

    pars = model.symbols
    for b in circular.balances(model):
        s = b.sense
        entry = {"tangential_has_R": bool(b.tangential.has(S.R))}
        if b.closed_form is not None:
            flat = [e for d in b.closed_form for e in (d[S.R], d[S.V])]
            entry["closed"] = add(pars, flat, "mpmath", False)
            entry["closed_count"] = len(b.closed_form)
        entry["balances_numpy"] = add((S.R, S.V) + pars, [b.radial, b.tangential], ["numpy", "scipy"])
        entry["balances_mpmath"] = add((S.R, S.V) + pars, [b.radial, b.tangential], "mpmath")
        P, sub = corotating.characteristic_in_entries(model, s, closed=False)
        names = sorted(sub, key=str)
        entry["entries"] = add((S.R, S.Omega) + pars, [sub[e] for e in names], "mpmath")
        if not model.has_delay:
            entry["coefficients"] = add(names, sp.Poly(P, S.lam).all_coeffs(), "mpmath", False)
        A0, Ad, _, _ = corotating.matrices(model, s, closed=False)
        entry["A0"] = add((S.R, S.Omega) + pars, A0.tolist(), "mpmath")
        entry["Ad"] = add((S.R, S.Omega) + pars, Ad.tolist(), "mpmath")
        if model.has_delay:
            entry["delay"] = add(pars, model.delay, "mpmath", False)
        else:
            J = linearize.jacobian(model, s, reduce=False)
            entry["inertial"] = add((S.tau, S.R, S.Omega) + pars, [J[i, j] for i in (0, 1) for j in (0, 2, 1, 3)],
                                    ["numpy", "scipy"])
            try:
                _, rows = tones.rotating_frame(model, s, free=True)
                entry["rows"] = add(tones.JETS + (S.R, S.Omega) + pars, list(rows), "mpmath")
                if all(r.is_polynomial(*tones.JETS) for r in rows):
                    # the exact Taylor coefficients, monomial by monomial (a polynomial force)
                    polys = [sp.Poly(r, *tones.JETS).terms() for r in rows]
                    entry["row_monomials"] = [[list(m) for m, _ in pl] for pl in polys]
                    entry["row_coefficients"] = add((S.R, S.Omega) + pars, [c for pl in polys for _, c in pl], "mpmath")
            except (ModelError, RuntimeError) as err:
                entry["rows_error"] = str(err)
        payload["senses"][str(s)] = entry
    return {"functions": fns, "payload": payload}


def compiled(key: str, load) -> "CompiledModel":
    """The compiled model `key` (cached); `load()` builds the PlanarModel on a miss."""
    rec = generate(f"compiled/{key}", lambda: _spec(load()))
    return CompiledModel(rec["payload"], rec["functions"])


def builtin(name: str) -> "CompiledModel":
    """A built-in model (theory/models), compiled."""
    from rayleigh_walker.theory.models import BUILTIN
    if name not in BUILTIN:
        raise ModelError(f"model {name!r}: not a built-in model; allowed: {', '.join(BUILTIN)}")

    def load():
        from rayleigh_walker.theory.models import get
        return get(name)
    return compiled(f"builtin/{name}", load)


def from_file(path) -> "CompiledModel":
    """A user's model file, compiled; keyed by the file's content (a model seen before is not executed again)."""
    import hashlib
    import os
    if not os.path.isfile(path):
        raise ModelError(f"model file {str(path)!r}: not a file")
    with open(path, "rb") as fh:
        digest = hashlib.sha256(fh.read()).hexdigest()

    def load():
        from rayleigh_walker.theory.models.planar import load_model
        return load_model(path)
    return compiled(f"file/{digest}", load)


def of_model(model) -> "CompiledModel":
    """A PlanarModel given as an object (from Python), compiled for this process only (not cached: an object
    has no stable key)."""
    from rayleigh_walker.theory.machinery.codegen import _build_and_store, enabled, set_enabled
    was = enabled()
    set_enabled(False)
    try:
        rec = _build_and_store(f"object/{id(model)}", lambda: _spec(model))
    finally:
        set_enabled(was)
    return CompiledModel(rec["payload"], rec["functions"])


class CompiledModel:
    """A model's generated code and data (see the module docstring); no SymPy needed to use it."""

    def __init__(self, payload: dict, functions: list):
        self.payload = payload
        self.functions = functions
        self.name = payload["name"]
        self.units = payload["units"]
        self.description = payload["description"]
        self.has_delay = payload["has_delay"]
        self.chiral = payload["chiral"]
        self.equations = payload["equations"]
        self.notes = list(payload["notes"])
        self.search = {k: tuple(v) for k, v in payload["search"].items()}
        self.parameter_names = tuple(p[0] for p in payload["parameters"])

    def _fn(self, sense: int, what: str):
        i = self.payload["senses"][str(sense)].get(what)
        return None if i is None else self.functions[i]

    def sense_info(self, sense: int) -> dict:
        return self.payload["senses"][str(sense)]

    def values(self, **given) -> dict:
        """{name: float} of every parameter: the defaults, with `given` replacing some (checked: a finite
        number, positive where the parameter is declared positive)."""
        out = {}
        for name, default, positive, nonneg in self.payload["parameters"]:
            out[name] = float(default)
        for name, v in given.items():
            spec = next((p for p in self.payload["parameters"] if p[0] == name), None)
            if spec is None:
                raise ParameterError(f"{name}: not a parameter of model {self.name!r}; allowed: "
                                     f"{', '.join(self.parameter_names) or 'none'}")
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(float(v)):
                raise ParameterError(f"{name}={v!r}: not a finite number; allowed: a finite real number")
            if spec[2] and not v > 0:
                raise ParameterError(f"{name}={v!r}: allowed: a number > 0 (declared positive)")
            if spec[3] and not v >= 0:
                raise ParameterError(f"{name}={v!r}: allowed: a number >= 0 (declared nonnegative)")
            out[name] = float(v)
        return out

    def point(self, values: dict) -> list:
        return [values[n] for n in self.parameter_names]

    # generated code, by sense
    def closed(self, sense):
        return self._fn(sense, "closed")

    def balances(self, sense, backend="mpmath"):
        return self._fn(sense, f"balances_{backend}")

    def coefficients(self, sense):
        """(R, Omega, *parameters) -> the characteristic polynomial's coefficients, highest first (mpmath)."""
        ent, co = self._fn(sense, "entries"), self._fn(sense, "coefficients")
        return lambda *a: co(*ent(*a))

    def entries(self, sense):
        return self._fn(sense, "entries")

    def A0(self, sense):
        return self._fn(sense, "A0")

    def Ad(self, sense):
        return self._fn(sense, "Ad")

    def delay(self):
        return self._fn(1, "delay")

    def inertial(self, sense):
        """(t, R, Omega, *parameters) -> the 8 entries of rows 2 and 4 of A(t) (numpy), state (x_1, x_1', y_1, y_1')."""
        return self._fn(sense, "inertial")

    def rows(self, sense):
        return self._fn(sense, "rows")

    def row_polynomials(self, sense):
        """(R, Omega, *parameters) -> [{monomial: coefficient}] of the two rows, where they are polynomial; else None."""
        fn, mons = self._fn(sense, "row_coefficients"), self.sense_info(sense).get("row_monomials")
        if fn is None:
            return None

        def rows(*a):
            vals, out, k = fn(*a), [], 0
            for ms in mons:
                out.append({tuple(m): vals[k + i] for i, m in enumerate(ms)})
                k += len(ms)
            return out
        return rows

    def latex(self) -> str:
        return self.payload["latex"]
