"""Pipeline step 8: the energy balance (Sec. III C): E = v^2/2 + U(x) and the power of the non-conservative rest.

The conservative part of a model is a(x, 0), the acceleration at rest; where it is curl-free it is
-grad U with U(x, y) = -int a(., 0) . dx from the origin (or the model names U). The rest,
a(x, v) - a(x, 0), does the power dE/dt = v . (a(x, v) - a(x, 0)). With v = V (cos phi, sin phi), the
balance depends on the speed V only for an isotropic friction; its roots are the fixed points of the
speed, stable where d(dE/dt)/d(V^2) < 0. For the paper's model: U = r^2/2 and dE/dt = Gamma v^2 (1 - v^2).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Derived, Trace, compare
from rayleigh_walker.theory.models.planar import ModelError, PlanarModel

v = sp.Symbol("v", nonnegative=True)       # the speed |v|
Edot = sp.Symbol("Edot", real=True)
S.LATEX_NAMES.update({Edot: r"\dot{E}"})


@lru_cache(maxsize=None)
def potential(model: PlanarModel):
    """U(x, y) of the conservative part a(x, 0), or None where a(x, 0) is not curl-free."""
    if model.potential is not None:
        return model.potential
    x, y = model.position
    rest = {model.velocity[0]: 0, model.velocity[1]: 0}
    ax, ay = (sp.expand(a.subs(rest)) for a in model.acceleration)
    if not sp.simplify(sp.diff(ax, y) - sp.diff(ay, x)) == 0:
        return None
    s = sp.Dummy("s")
    U = -sp.integrate(ax.subs({x: s, y: 0}), (s, 0, x)) - sp.integrate(ay.subs(y, s), (s, 0, y))
    return sp.simplify(U)


@lru_cache(maxsize=None)
def derive(model: PlanarModel) -> dict[str, Derived]:
    """'energy-balance': dE/dt as a function of the speed (or of the state where it is not isotropic)."""
    if model.has_delay:
        raise ModelError(f"model {model.name!r} has a delay: its energy balance is not a function of the state")
    U = potential(model)
    if U is None:
        raise ModelError(f"model {model.name!r}: a(x, 0) is not curl-free, so it has no potential part")
    (x, y), (vx, vy) = model.position, model.velocity
    tr = Trace()
    energy = tr.premise(f"E = v^2/2 + U(x), U = -int a(x, 0) . dx = {sp.sstr(U)}", (vx**2 + vy**2) / 2 + U)
    rest = [sp.expand(a - a.subs({vx: 0, vy: 0})) for a in model.acceleration]
    dE = tr.apply("differentiate", "dE/dt = v . (a(x, v) - a(x, 0)) (the conservative part cancels with dU/dt)",
                  lambda _: sp.expand(vx * rest[0] + vy * rest[1]), energy)
    phi = sp.Symbol("phi", real=True)
    in_v = tr.apply("substitute", "v = v (cos phi, sin phi)",
                    lambda e: sp.factor(sp.trigsimp(e.subs({vx: v * sp.cos(phi), vy: v * sp.sin(phi)}))), dE)
    isotropic = not (in_v.has(phi) or in_v.has(x) or in_v.has(y))
    if not isotropic:
        tr.record("identify", "dE/dt depends on more than the speed: the balance is kept in the state", dE)
    eq = sp.Eq(Edot, in_v if isotropic else dE)
    printed = (model.paper_forms or {}).get("energy-balance")
    cmp = compare(eq, sp.Eq(Edot, printed)) if printed is not None else None
    d = tr.done("energy-balance", f"{model.name}: Sec. III C, dE/dt of the non-conservative part", eq, cmp,
                ("rotation-equivariance",))
    return {d.label: d}


@lru_cache(maxsize=None)
def fixed_points(model: PlanarModel):
    """Roots of dE/dt in the speed v >= 0, with the slope d(dE/dt)/d(v^2) there (negative = attracting)."""
    rhs = derive(model)["energy-balance"].rhs
    if not rhs.free_symbols <= {v, *model.symbols}:
        raise ModelError(f"model {model.name!r}: its energy balance depends on more than the speed")
    w = sp.Symbol("w", nonnegative=True)                # w = v^2
    slope = sp.expand(rhs.subs(v, sp.sqrt(w))).diff(w)
    vals = dict(model.parameters)
    roots = [r for r in sp.solve(sp.Eq(rhs, 0), v) if r.is_real is not False]
    out = []
    for root in sorted(roots, key=lambda r: float(r.subs(vals))):
        s = sp.simplify(slope.subs(w, root**2))
        stable = s.is_negative
        if stable is None:
            stable = bool(float(s.subs(vals)) < 0)
        out.append({"v": root, "slope": s, "stable": bool(stable)})
    return out


def equipartition(model: PlanarModel, sense: int = 1):
    """On the limit cycle (the stable root v of dE/dt, the closed-form orbit of `circular`): E_k and E_p."""
    from rayleigh_walker.theory.steps.circular import balance
    (v0,) = [p["v"] for p in fixed_points(model) if p["stable"] and p["v"] != 0]
    b = balance(model, sense)
    (Rv, _, _), = b.orbit_exprs()
    x, y = model.position
    return {"E_k": v0**2 / 2, "E_p": potential(model).subs({x: Rv, y: 0})}


@lru_cache(maxsize=None)
def lambdified_balance(model: PlanarModel, backend="numpy"):
    """(v, *parameters) -> dE/dt (generated)."""
    return sp.lambdify((v,) + model.symbols, derive(model)["energy-balance"].rhs, modules=backend)
