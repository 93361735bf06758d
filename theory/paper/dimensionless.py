"""The model: the paper's Eq. (2) and its reduction to the dimensionless Eq. (3).

Premise (Eq. (2)): dV/dt = -omega^2 r - (1/T_V) V ((V/V_0)^2 - 1), componentwise for
r = (X(t), Y(t)). The paper's scalings r -> r omega/V_0, v = V/V_0, t -> omega t are applied as a
substitution X(t) = (V_0/omega) x(omega t); dividing by the acceleration scale V_0 omega and
collecting the friction term *produces* the coefficient Gamma = 1/(omega T_V).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from rayleigh_walker.theory.paper import printed as P
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Derived, Trace, compare
from rayleigh_walker.theory.machinery.dimensions import DIMENSIONS, is_consistent
from rayleigh_walker.theory.machinery.validation import ParameterError, finite_real

X, Y = sp.Function("X"), sp.Function("Y")       # dimensional position components
x, y = sp.Function("x"), sp.Function("y")       # dimensionless position components

DIMS = {**DIMENSIONS, X(S.t): DIMENSIONS[S.V_0] * DIMENSIONS[S.t],
        Y(S.t): DIMENSIONS[S.V_0] * DIMENSIONS[S.t]}


def dimensional_premise() -> sp.Eq:
    """Eq. (2) in Cartesian components."""
    t = S.t
    Vx, Vy = X(t).diff(t), Y(t).diff(t)
    speed2 = (Vx**2 + Vy**2) / S.V_0**2
    lhs = sp.Matrix([Vx.diff(t), Vy.diff(t)])
    rhs = sp.Matrix([-S.omega**2 * X(t) - Vx * (speed2 - 1) / S.T_V,
                     -S.omega**2 * Y(t) - Vy * (speed2 - 1) / S.T_V])
    return sp.Eq(lhs, rhs, evaluate=False)


#: the paper's scalings: lengths in V_0/omega, times in 1/omega
LENGTH_SCALE = S.V_0 / S.omega
TIME_SCALE = 1 / S.omega


def _scale(eq: sp.Eq) -> sp.Eq:
    """Substitute X(t) = (V_0/omega) x(omega t), Y likewise, then t = tau/omega."""
    t, tau = S.t, S.tau
    xi = sp.Dummy("xi")
    rep = {X: sp.Lambda(xi, LENGTH_SCALE * x(xi / TIME_SCALE)),
           Y: sp.Lambda(xi, LENGTH_SCALE * y(xi / TIME_SCALE))}
    lhs = eq.lhs.subs(rep).doit().subs(t, tau * TIME_SCALE).doit()
    rhs = eq.rhs.subs(rep).doit().subs(t, tau * TIME_SCALE).doit()
    return sp.Eq(lhs, rhs, evaluate=False)


def _divide(eq: sp.Eq, factor) -> sp.Eq:
    return sp.Eq(sp.expand(eq.lhs / factor), sp.expand(eq.rhs / factor), evaluate=False)


@lru_cache(maxsize=None)
def derive() -> dict[str, Derived]:
    """Derive Eq. (3) and Gamma from Eq. (2). Returns the three labelled results."""
    tau = S.tau
    tr = Trace()
    prem = tr.premise("Eq. (2): dV/dt = -omega^2 r - (1/T_V) V((V/V_0)^2 - 1), components of r = (X, Y)",
                      dimensional_premise())
    ok, why = is_consistent(prem, DIMS)
    if not ok:
        raise RuntimeError(f"Eq. (2) is not dimensionally consistent: {why}")
    tr.record("check", f"dimensions of Eq. (2): {why}", prem)
    dimensional = tr.done("rayleigh-dimensional", "Eq. (2)", prem)

    tr2 = Trace(list(tr.steps))
    scaled = tr2.apply("substitute", "X(t) = (V_0/omega) x(omega t), Y likewise; t = tau/omega",
                       _scale, prem)
    reduced = tr2.apply("simplify", "divide both sides by the acceleration scale V_0 omega",
                        lambda e: _divide(e, S.V_0 * S.omega), scaled)
    xd, yd = x(tau).diff(tau), y(tau).diff(tau)
    friction = xd * (1 - (xd**2 + yd**2))
    coeff = sp.simplify((reduced.rhs[0] + x(tau)) / friction)
    if coeff.has(x(tau)) or coeff.has(y(tau)) or coeff.has(xd):
        raise RuntimeError(f"the friction term does not factor as c x'(1 - v^2): c = {coeff}")
    tr2.record("identify", "collect the friction term: x'' = -x + c x'(1 - (x'^2 + y'^2)); c is", coeff)
    gamma_eq = sp.Eq(S.Gamma, coeff)
    gamma_def = Derived("gamma-definition", "Sec. III B, Gamma = 1/(omega T_V)", gamma_eq,
                        tuple(tr2.steps),
                        compare(gamma_eq, sp.Eq(S.Gamma, 1 / (S.omega * S.T_V))),
                        premises=("rayleigh-dimensional",))
    (T_V_of_Gamma,) = sp.solve(gamma_eq, S.T_V)
    dim_rhs = reduced.rhs.subs(S.T_V, T_V_of_Gamma).applyfunc(
        lambda e: sp.collect(sp.expand(e), S.Gamma, sp.factor))
    dimless = tr2.record("substitute", f"T_V = {sp.sstr(T_V_of_Gamma)} (the definition of Gamma), collect Gamma",
                         sp.Eq(reduced.lhs, dim_rhs, evaluate=False))
    if dimless.has(S.omega, S.V_0, S.T_V):
        raise RuntimeError(f"Eq. (3) still holds a dimensional parameter: {dimless}")
    # the paper's printed Eq. (3), typed only as the comparison target
    paper3 = sp.Eq(sp.Matrix([x(tau).diff(tau, 2), y(tau).diff(tau, 2)]),
                   sp.Matrix([-x(tau) + S.Gamma * xd * (1 - (xd**2 + yd**2)),
                              -y(tau) + S.Gamma * yd * (1 - (xd**2 + yd**2))]), evaluate=False)
    same = (dimless.lhs - paper3.lhs) == sp.zeros(2, 1) and \
        (dimless.rhs - paper3.rhs).applyfunc(sp.expand) == sp.zeros(2, 1)
    from rayleigh_walker.theory.machinery.derived import Comparison
    dimless_d = tr2.done("rayleigh-dimensionless", "Eq. (3)", dimless,
                         Comparison(paper3, same, "componentwise identical" if same else "differs"),
                         premises=("rayleigh-dimensional", "gamma-definition"))
    return {d.label: d for d in (dimensional, gamma_def, dimless_d)}


# ---- generated callables -------------------------------------------------------------------

_state = sp.symbols("x xdot y ydot", real=True)


@lru_cache(maxsize=None)
def rhs_dimensional(backend: str = "numpy"):
    """f(X, VX, Y, VY, omega, T_V, V_0) -> (VX, AX, VY, AY) in SI units, generated from Eq. (2)."""
    eq = derive()["rayleigh-dimensional"].equation
    t = S.t
    sx, sxd, sy, syd = _state
    m = {X(t).diff(t): sxd, Y(t).diff(t): syd}
    acc = [e.subs(m).subs({X(t): sx, Y(t): sy}) for e in eq.rhs]
    return sp.lambdify((sx, sxd, sy, syd, S.omega, S.T_V, S.V_0), (sxd, acc[0], syd, acc[1]),
                       modules=backend)


@lru_cache(maxsize=None)
def _conversions():
    g = derive()["gamma-definition"].equation
    gamma_of = sp.lambdify((S.omega, S.T_V), g.rhs)
    (omega_sol,) = sp.solve(sp.Eq(S.Gamma, g.rhs), S.omega)
    omega_of = sp.lambdify((S.Gamma, S.T_V), omega_sol)
    return gamma_of, omega_of


# ---- the parameter object ------------------------------------------------------------------

@dataclass(frozen=True)
class Parameters:
    """Physical parameters of a walker in a harmonic well (SI units) and their dimensionless forms.

    Defaults follow the paper: lambda_F = 4.75 mm, T_F = 0.025 s, T_V = 0.14 s, V_0 = 10 mm/s
    (the paper's drops walk at 5-15 mm/s), omega such that Gamma = 25.5 (Fig. 2(b)).
    Dimensionless units (Eq. (3)): time in 1/omega, lengths in V_0/omega = R.
    """

    V_0: float = P.DROP_SPEED.si
    omega: float | None = None
    T_V: float = P.T_V.si
    lambda_F: float = P.LAMBDA_F.si
    T_F: float = P.T_F.si
    Gamma_value: float | None = None

    def __post_init__(self):
        for name in ("V_0", "T_V", "lambda_F", "T_F"):
            unit = {"V_0": "m/s", "T_V": "s", "lambda_F": "m", "T_F": "s"}[name]
            object.__setattr__(self, name, finite_real(name, getattr(self, name), positive=True, unit=unit))
        gamma_of, omega_of = _conversions()
        if self.omega is None and self.Gamma_value is None:
            object.__setattr__(self, "Gamma_value", P.GAMMA_EXPERIMENT.value)
        if self.omega is not None and self.Gamma_value is not None:
            raise ParameterError(f"omega={self.omega!r} and Gamma={self.Gamma_value!r}: give one, not both")
        if self.omega is None:
            g = finite_real("Gamma", self.Gamma_value, positive=True)
            object.__setattr__(self, "omega", float(omega_of(g, self.T_V)))
        else:
            object.__setattr__(self, "omega", finite_real("omega", self.omega, positive=True, unit="rad/s"))
        object.__setattr__(self, "Gamma_value", float(gamma_of(self.omega, self.T_V)))

    @classmethod
    def from_dimensionless(cls, Gamma: float, V_0: float = P.DROP_SPEED.si, T_V: float = P.T_V.si, **kw):
        return cls(V_0=V_0, T_V=T_V, Gamma_value=Gamma, **kw)

    @property
    def Gamma(self) -> float:
        return self.Gamma_value

    @property
    def R(self) -> float:
        """Length unit V_0/omega (m): the radius of the circular attractor."""
        return self.V_0 / self.omega

    @property
    def T_R(self) -> float:
        """Orbital period 2 pi/omega (s)."""
        return 2 * 3.141592653589793 / self.omega

    @property
    def k_F(self) -> float:
        return 2 * 3.141592653589793 / self.lambda_F

    def to_dimensionless(self, t=None, r=None, v=None):
        """Convert times (s), lengths (m), speeds (m/s) to the units of Eq. (3)."""
        out = {}
        if t is not None:
            out["t"] = t * self.omega
        if r is not None:
            out["r"] = r / self.R
        if v is not None:
            out["v"] = v / self.V_0
        return out

    def to_physical(self, t=None, r=None, v=None):
        """Inverse of `to_dimensionless`."""
        out = {}
        if t is not None:
            out["t"] = t / self.omega
        if r is not None:
            out["r"] = r * self.R
        if v is not None:
            out["v"] = v * self.V_0
        return out

    def as_dict(self) -> dict:
        return {"V_0": self.V_0, "omega": self.omega, "T_V": self.T_V, "lambda_F": self.lambda_F,
                "T_F": self.T_F, "Gamma": self.Gamma, "R": self.R, "T_R": self.T_R}


# --- the paper's model as the pipeline's input -------------------------------------------------------------

@lru_cache(maxsize=None)
def planar_model():
    """Eq. (3) as a PlanarModel (the built-in 'rayleigh' is this object): the acceleration is the right-hand
    side of the derived Eq. (3), not typed; the printed forms come from theory.paper.printed; default Gamma the
    paper's experimental 25.5."""
    from rayleigh_walker.theory.models.planar import PlanarModel
    xs, ys, v_x, v_y = sp.symbols("x y v_x v_y", real=True)
    tau = S.tau
    eq3 = derive()["rayleigh-dimensionless"].equation
    jets = {x(tau).diff(tau): v_x, y(tau).diff(tau): v_y}
    pos = {x(tau): xs, y(tau): ys}
    acceleration = tuple(sp.expand(e.subs(jets).subs(pos)) for e in eq3.rhs)
    return PlanarModel(
        name="rayleigh",
        position=(xs, ys),
        velocity=(v_x, v_y),
        acceleration=acceleration,
        parameters={S.Gamma: P.GAMMA_EXPERIMENT.value},
        description="the paper's Eq. (3): the two-dimensional Rayleigh oscillator in a harmonic well",
        units="Eq. (3): time in 1/omega, lengths in V_0/omega, speeds in V_0",
        paper_forms=P.RAYLEIGH_FORMS,
        mode_names={"rotation": "neutral", "real": "fast", "pair+": "slow+", "pair-": "slow-"},
        latex_names={S.Gamma: r"\Gamma", v_x: r"\dot{x}", v_y: r"\dot{y}"},
        scales={"length": LENGTH_SCALE, "time": TIME_SCALE},
    )
