"""Evaluators of generated code: the numpy or mpmath wrappers that turn generated callables into the values
the numerics use (no SymPy). The recipes that generate the callables belong to the steps; these wrappers only
shape what they return, so that a function generated now and one loaded from the cache behave the same.
"""
from __future__ import annotations

import math

BACKENDS = ("numpy", "mpmath")


def check_backend(backend: str, allowed=BACKENDS) -> str:
    if backend not in allowed:
        raise ValueError(f"backend={backend!r}: allowed are {', '.join(repr(b) for b in allowed)}")
    return backend


def precision_for(g, base: int = 30) -> int:
    """mpmath digits for closed forms (Cardano) at parameter g: they cancel about 2 |log10 g| digits
    (for the paper's model Re lambda_+- ~ -1/(2 Gamma) from terms of order Gamma; lambda_f ~ -Gamma)."""
    return base + 3 * int(math.ceil(abs(math.log10(float(g)))))


def named_values(fn, names, backend: str):
    """parameter -> {name: value} of a generated fn(parameter) -> [values in the order of names].

    numpy: complex arrays broadcast to the parameter's shape; mpmath: mpc at digits sized to the parameter
    (precision_for), or `dps` when given."""
    check_backend(backend)
    names = list(names)
    if backend == "numpy":
        import numpy as np

        def f(g):
            g = np.asarray(g, dtype=complex)
            return {m: np.asarray(v, dtype=complex) * np.ones_like(g) for m, v in zip(names, fn(g))}
        return f
    import mpmath

    def f(g, dps: int | None = None):
        with mpmath.workdps(dps or precision_for(g)):
            return {m: mpmath.mpc(v) for m, v in zip(names, fn(mpmath.mpf(g)))}
    return f


def tone_table(rows, roots_fn, fns, backend: str):
    """The evaluator of a tone table: parameter -> rows with frequency and decay, sorted by order, then
    frequency, then decay. rows: [{order, combination, origin, rotation}]; roots_fn(parameter) -> the exact
    roots; fns(*roots) -> [(frequency, decay)] in the order of rows."""
    check_backend(backend)
    if backend == "mpmath":
        import mpmath
    else:
        import numpy as np

    def f(g):
        if backend == "mpmath":
            with mpmath.workdps(max(mpmath.mp.dps, precision_for(g))):
                lams = [mpmath.mpc(v) for v in roots_fn(mpmath.mpf(g))]
                vals = fns(*lams)
        else:
            lams = [complex(v) for v in roots_fn(complex(g))]
            vals = fns(*lams)
        out = []
        for r, (fr, de) in zip(rows, vals):
            if backend == "numpy":
                fr, de = float(np.real(fr)), float(np.real(de))
            else:
                fr, de = mpmath.mpf(mpmath.re(fr)), mpmath.mpf(mpmath.re(de))
            out.append({"order": r["order"], "combination": r["combination"], "origin": r["origin"],
                        "frequency": fr, "decay": de, "rotation": r["rotation"]})
        out.sort(key=lambda d: (d["order"], float(d["frequency"]), float(d["decay"])))
        return out
    return f


def matrix_4x4(fn):
    """(t, *args) -> A(t) as a numpy array (..., 4, 4), from a generated fn(t, *args) -> the 8 entries of rows
    2 and 4 (state (x_1, x_1', y_1, y_1'); rows 1 and 3 are x_1' and y_1'). The one assembly of A(t)."""
    import numpy as np

    def A(t, *args):
        t = np.asarray(t, float)
        out = np.zeros(t.shape + (4, 4))
        out[..., 0, 1] = out[..., 2, 3] = 1.0
        for k, v in enumerate(fn(t, *args)):
            out[..., 1 if k < 4 else 3, k % 4] = v
        return out
    return A


MODULES = {"numpy": ["numpy", "scipy"], "math": ["math", "scipy"], "mpmath": "mpmath"}


def modules_for(backend: str):
    """The lambdify modules of a back end name (the one table): numpy and math with scipy's special functions."""
    if backend not in MODULES:
        raise ValueError(f"backend={backend!r}: allowed: {', '.join(repr(b) for b in MODULES)}")
    return MODULES[backend]
