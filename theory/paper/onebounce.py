"""The untruncated one-bounce pilot-wave model of the appendix, its steady states and their stability.

Model (SI units), premise of the appendix without its truncations:

    m dV/dt = -kappa r - mu_0 V - C grad_X h |_{X = r(t)},   h(X, t) = h_0 J_0(k_F |X - r(t - T_F)|).

State: r(t) = (x, y) [m] and V(t) = dr/dt [m/s]. History: r(s) for s in [t - T_F, t]; only the
delayed position r(t - T_F) enters. Parameters: m [kg], mu_0 [kg/s], C h_0 = Ch_0 [N m]
(the product only), k_F [1/m], T_F [s], kappa [N/m]. With Delta = r(t) - r(t - T_F) the wave force
is derived (SymPy gradient) as

    F_wave = Ch_0 k_F J_1(k_F |Delta|) Delta/|Delta|,

directed from the last impact to the drop. Derived here:

* free walking, Delta = V T_F: the same balance as the appendix's untruncated free speed
  (`propulsion`, free-speed-exact), compared symbolically;
* circular orbits r = R (cos Omega t, sin Omega t): the pipeline's tangential and radial balances
  (theory.steps.circular, on the model of models/builtin/one_bounce.py) and, eliminating the Bessel factor between
  them, the exact frequency relation kappa = m Omega^2 + mu_0 Omega tan(Omega T_F/2), which does not
  involve R (the chord from the last impact leans outward by Omega T_F/2, so the radial wave force is
  mu_0 V tan(Omega T_F/2));
* the radius prefactor a = omega/Omega (omega^2 = kappa/m) in the short-memory limit
  eps = omega T_F -> 0 at fixed nu = mu_0 T_F/m: a = sqrt(1 + nu/2) + O(eps^2); the leading
  term is a wave-induced added mass m + mu_0 T_F/2 in the radial balance;
* the calibration to the Rayleigh model: gamma_0 = m/T_V and the exact free speed V_0 fix mu_0 and
  Ch_0 once z = k_F V_0 T_F is known;
* the linearisation about the orbit in the co-rotating frame: the pipeline's step (theory.steps.corotating),
  s' = A_0 s + A_1 s(t - T_F), s = (u, u'), whose characteristic roots lambda (Re < 0 except the rotation
  mode lambda = 0) decide stability. Only its delay term is particular to this model; the same step on
  the paper's model gives the Floquet polynomial lambda (lambda^3 + 2 Gamma lambda^2 + 4 lambda + 4 Gamma).
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Derived, Trace, compare, is_zero

Ch_0 = sp.Symbol("Ch_0", positive=True)            # the product C h_0 [N m] (F = C h_0 k_F J_1)
R = sp.Symbol("R", positive=True)                  # orbit radius [m]
Omega = sp.Symbol("Omega", positive=True)          # orbital angular frequency [rad/s]
nu = sp.Symbol("nu", positive=True)                # mu_0 T_F/m
a_pref = sp.Symbol("a", positive=True)             # radius prefactor omega/Omega
S.LATEX_NAMES.update({Ch_0: "C h_0", Omega: r"\Omega", nu: r"\nu"})

X1, X2 = sp.symbols("X_1 X_2", real=True)          # field point
x, y, vx, vy = sp.symbols("x y v_x v_y", real=True)          # r(t), V(t)
xd, yd = sp.symbols("x_d y_d", real=True)                    # r(t - T_F)
PARAMS = (S.m, S.mu_0, Ch_0, S.k_F, S.T_F, S.kappa)
STATE = (x, y, vx, vy)
DELAYED = (xd, yd)


# --- the model -------------------------------------------------------------------------------

def wave_field():
    """h at the field point X from the last impact at r(t - T_F) = (x_d, y_d), with C h_0 -> Ch_0/C."""
    return sp.besselj(0, S.k_F * sp.sqrt((X1 - xd) ** 2 + (X2 - yd) ** 2))


@lru_cache(maxsize=None)
def _force_trace():
    tr = Trace()
    hx = tr.premise("one-bounce field h = h_0 J_0(k_F |X - r(t - T_F)|), r(t - T_F) = (x_d, y_d); "
                    "F_wave = -C grad_X h at X = r(t) = (x, y)", S.h_0 * wave_field())
    g = tr.apply("differentiate", "grad_X h (SymPy diff of the Bessel field)",
                 lambda e: sp.Matrix([e.diff(X1), e.diff(X2)]), hx)
    F = tr.apply("substitute", "at the drop X = r(t); F_wave = -C grad h with C h_0 = Ch_0",
                 lambda e: (-S.C * e.subs({X1: x, X2: y})).subs(S.C, Ch_0 / S.h_0), g)
    return tr, F.applyfunc(sp.simplify)


def wave_force():
    """F_wave(r, r_d) as a 2-vector in x, y, x_d, y_d (derived)."""
    return _force_trace()[1]


# --- steady states ---------------------------------------------------------------------------

def _half_angle(e):
    """cos(Omega T_F) = 1 - 2 sin^2(psi), sin(Omega T_F) = 2 sin(psi) cos(psi), psi = Omega T_F/2 in (0, pi/2)."""
    s, c = sp.Symbol("s_psi", positive=True), sp.Symbol("c_psi", positive=True)
    e = e.subs({sp.cos(Omega * S.T_F): 1 - 2 * s**2, sp.sin(Omega * S.T_F): 2 * s * c})
    e = sp.simplify(e).subs(sp.sqrt(c**2 + s**2), 1)
    if e.has(c**2 + s**2):
        raise RuntimeError(f"half-angle form left sin^2 + cos^2 in {e}")
    psi = Omega * S.T_F / 2
    return e.subs({s: sp.sin(psi), c: sp.cos(psi)})


def _paper_drop() -> dict:
    """The paper's drop: m from the diameter and the assumed density, kappa from Gamma = 25.5, and mu_0, C h_0
    calibrated to T_V = m/gamma_0 and the exact free speed V_0 = 10 mm/s."""
    import math

    import mpmath

    from rayleigh_walker.theory.paper import printed as paper
    m = paper.ASSUMED_DENSITY * math.pi * paper.DROP_DIAMETER.si ** 3 / 6
    T_V, V_0, T_F = paper.T_V.si, paper.DROP_SPEED.si, paper.T_F.si
    k_F = 2 * math.pi / paper.LAMBDA_F.si
    kappa = m / (paper.GAMMA_EXPERIMENT.value * T_V) ** 2
    fmu, fch = calibration_functions()
    with mpmath.workdps(30):
        mu_0, Ch_0v = float(fmu(m / T_V, k_F * V_0 * T_F, k_F, T_F)), float(fch(m / T_V, k_F * V_0 * T_F, k_F, T_F))
    return dict(zip(PARAMS, (m, mu_0, Ch_0v, k_F, T_F, kappa)))


@lru_cache(maxsize=None)
def model():
    """The one-bounce model as a PlanarModel, the pipeline's input (the built-in 'one-bounce' is this object):
    the delay equation with the derived wave force, at the paper's drop."""
    from rayleigh_walker.theory.models.planar import PlanarModel
    F = wave_force()
    return PlanarModel(
        name="one-bounce",
        position=(x, y), velocity=(vx, vy),
        acceleration=tuple((-S.kappa * c - S.mu_0 * v + f) / S.m for c, v, f in zip((x, y), (vx, vy), F)),
        parameters=_paper_drop(),
        delayed=(xd, yd), delay=S.T_F,
        description="the appendix's one-bounce model, untruncated: a delay equation",
        units="SI: m, s, kg",
        search={"radius": (1e-7, 1.0), "speed": (1e-6, 10.0)},
        latex_names={Ch_0: "C h_0", S.mu_0: r"\mu_0", S.kappa: r"\kappa", S.k_F: "k_F", S.T_F: "T_F"},
    )


@lru_cache(maxsize=None)
def orbit_balances():
    """(trace, radial balance, tangential balance) of the counter-clockwise circular orbit, as forces, in
    psi = Omega T_F/2: the pipeline's balances (theory.steps.circular) with V = R Omega, times -m."""
    from rayleigh_walker.theory.steps.circular import balance
    tr, _ = _force_trace()
    tr = Trace(list(tr.steps))
    b = balance(model(), 1)
    tr.premise("circular orbit r = R (cos Omega t, sin Omega t) in the delay equation: the pipeline's radial and "
               "tangential balances (theory.steps.circular; equivariance proved by symmetry)", sp.Tuple(b.radial, b.tangential))
    proj = sp.Matrix([-S.m * b.radial, -S.m * b.tangential]).subs(S.V, R * Omega).applyfunc(sp.expand)
    tr.record("project", "times -m: the residuals of m r'' + kappa r + mu_0 r' - F_wave = 0 on e_r and e_theta", proj)
    bal = tr.apply("substitute", "half angle psi = Omega T_F/2: |Delta| = 2 R sin(psi) (0 < Omega T_F < pi)",
                   lambda e: e.applyfunc(_half_angle), proj)
    return tr, bal[0], bal[1]


def _bessel_term(expr):
    terms = [b for b in expr.atoms(sp.besselj)]
    if len(terms) != 1:
        raise RuntimeError(f"expected one Bessel factor in {expr}, found {terms}")
    return terms[0]


@lru_cache(maxsize=None)
def orbit_relations():
    """The frequency relation kappa(Omega) and the radius equation, derived from the two balances."""
    tr, rad, tan = orbit_balances()
    Jb = _bessel_term(tan)
    Jsym = sp.Symbol("J")
    Jsol = sp.solve(tan.subs(Jb, Jsym), Jsym)
    if len(Jsol) != 1:
        raise RuntimeError(f"tangential balance is not linear in the Bessel factor: {Jsol}")
    tr.record("solve", "tangential balance for the Bessel factor J_1(2 k_F R sin psi)", sp.Eq(Jb, Jsol[0]))
    rad_noJ = sp.simplify(rad.subs(Jb, Jsol[0]))
    ksol = sp.solve(rad_noJ, S.kappa)
    if len(ksol) != 1:
        raise RuntimeError(f"radial balance does not fix kappa uniquely: {ksol}")
    kap = sp.simplify(ksol[0])
    if kap.has(R):
        raise RuntimeError(f"frequency relation depends on R: {kap}")
    freq = sp.Eq(S.kappa, sp.expand(kap))
    tr.record("substitute", "into the radial balance: R cancels, kappa as a function of Omega", freq)
    radius = sp.Eq(S.mu_0 * R * Omega, sp.expand(S.mu_0 * R * Omega - tan))
    return tr, freq, radius


@lru_cache(maxsize=None)
def short_memory_prefactor(order: int = 4):
    """a = omega/Omega as a series in eps = omega T_F at fixed nu = mu_0 T_F/m, to O(eps^order).

    From kappa = m omega^2 and the frequency relation: a^2 = 1 + (mu_0/(m Omega)) tan(Omega T_F/2),
    with Omega T_F = eps/a. Solved order by order (a = a_0 + a_2 eps^2 + ...)."""
    _, freq, _ = orbit_relations()
    e = S.eps
    # kappa = m omega^2, omega = eps/T_F, Omega = eps/(a T_F), mu_0 = nu m/T_F
    rel = (freq.rhs - freq.lhs).subs(S.kappa, S.m * (e / S.T_F) ** 2)
    rel = rel.subs(Omega, e / (a_pref * S.T_F)).subs(S.mu_0, nu * S.m / S.T_F)
    rel = sp.expand(sp.simplify(rel * S.T_F**2 / (S.m * e**2)) * a_pref**2)
    if rel.has(S.m, S.T_F):
        raise RuntimeError(f"prefactor relation is not a function of (a, nu, eps): {rel}")
    cs = sp.symbols(f"a_0:{order + 1}")
    ansatz = sum(cs[k] * e**k for k in range(0, order + 1, 2))
    ser = sp.expand(sp.series(rel.subs(a_pref, ansatz), e, 0, order + 1).removeO())
    sol = {}
    for k in range(0, order + 1, 2):
        ck = sp.expand(ser.coeff(e, k).subs(sol))
        if k == 0:
            roots = [r for r in sp.solve(ck, cs[0]) if r.subs(nu, 1).is_positive]
            if len(roots) != 1:
                raise RuntimeError(f"a_0 not unique: {roots}")
            sol[cs[0]] = roots[0]
        else:
            rk = sp.solve(ck, cs[k])
            if len(rk) != 1:
                raise RuntimeError(f"a_{k} not unique: {rk}")
            sol[cs[k]] = sp.factor(rk[0], deep=True)
    series = sum(sol[cs[k]] * e**k for k in range(0, order + 1, 2))
    return rel, series


@lru_cache(maxsize=None)
def calibration():
    """mu_0 and Ch_0 from gamma_0 (= m/T_V), the exact free speed V_0 and z = k_F V_0 T_F.

    Free walking -mu_0 V_0 + Ch_0 k_F J_1(z) = 0 together with gamma_0 = Ch_0 k_F^2 T_F/2 - mu_0
    (the derived appendix form). Returns {mu_0: ..., Ch_0: ...} in gamma_0, z, k_F, T_F."""
    from rayleigh_walker.theory.paper.propulsion import derive as derive_appendix
    d = derive_appendix()
    free = d["free-speed-exact"].equation.subs(S.C, Ch_0 / S.h_0)
    g0 = d["gamma0"].equation.subs(S.C, Ch_0 / S.h_0)
    Vz = S.z / (S.k_F * S.T_F)
    sol = sp.solve([free.subs(S.V, Vz), g0], [S.mu_0, Ch_0], dict=True)
    if len(sol) != 1:
        raise RuntimeError(f"calibration not unique: {sol}")
    return {k: sp.simplify(v) for k, v in sol[0].items()}


# --- linearisation in the rotating frame: the pipeline's co-rotating step (theory.steps.corotating) ----------

# --- derivation entry ------------------------------------------------------------------------

@lru_cache(maxsize=None)
def derive() -> dict[str, Derived]:
    from rayleigh_walker.theory.paper.propulsion import derive as derive_appendix
    tr, F = _force_trace()
    Fsym = sp.Matrix(sp.symbols("F_x F_y", real=True))
    force = Derived("one-bounce-force", "Appendix premise, F_wave = -C grad h at the drop, untruncated",
                    sp.Eq(Fsym, F), tuple(tr.steps), None, ("wave-force",))

    # free walking: Delta = V T_F e, dV/dt = 0, no well
    th = sp.Symbol("theta", real=True)
    e = sp.Matrix([sp.cos(th), sp.sin(th)])
    Ffree = F.subs({xd: x - S.V * S.T_F * e[0], yd: y - S.V * S.T_F * e[1]}, simultaneous=True)
    tang = sp.simplify(sp.trigsimp(Ffree.dot(e)))
    free_eq = sp.Eq(S.mu_0 * S.V, tang)
    exact = derive_appendix()["free-speed-exact"].equation.subs(S.C, Ch_0 / S.h_0)
    tr_free = Trace(list(tr.steps))
    tr_free.record("substitute", "uniform walking r(t) - r(t - T_F) = V T_F (cos theta, sin theta), kappa = 0, "
                   "dV/dt = 0: tangential balance", free_eq)
    free = Derived("one-bounce-free-speed", "Appendix: the free walking speed of the one-bounce model", free_eq,
                   tuple(tr_free.steps),
                   compare(free_eq, exact, "identical to the appendix's untruncated balance (free-speed-exact)"),
                   ("one-bounce-force", "free-speed-exact"))

    trb, rad, tan = orbit_balances()
    bal = Derived("one-bounce-orbit-balance", "circular orbit of the one-bounce model: radial and tangential balances",
                  sp.Eq(sp.Matrix(sp.symbols("f_r f_theta")), sp.Matrix([rad, tan])), tuple(trb.steps), None,
                  ("one-bounce-force",))
    trf, freq, radius = orbit_relations()
    fr = Derived("one-bounce-orbital-frequency", "beyond the paper: kappa = m Omega^2 + mu_0 Omega tan(Omega T_F/2)",
                 freq, tuple(trf.steps), None, ("one-bounce-orbit-balance",))
    rr = Derived("one-bounce-orbit-radius", "beyond the paper: tangential balance fixes R given Omega",
                 radius, tuple(trf.steps), None, ("one-bounce-orbit-balance",))

    rel, series = short_memory_prefactor()
    trp = Trace(list(trf.steps))
    trp.record("substitute", "kappa = m omega^2, eps = omega T_F, Omega T_F = eps/a, nu = mu_0 T_F/m", sp.Eq(rel, 0))
    trp.record("series", "a = a_0 + a_2 eps^2 + a_4 eps^4, solved order by order", series)
    # no printed form: the paper gives a ~ 1.2 as a measurement (the ledger's orbit-prefactor); the
    # leading term sqrt(1 + nu/2) reads as an added mass m + mu_0 T_F/2 in the radial balance
    pref = Derived("orbit-prefactor-short-memory", "Sec. II B, a = omega/Omega = R omega/V with V = R Omega the orbital "
                   "speed: one-bounce model, short memory",
                   sp.Eq(a_pref, series), tuple(trp.steps), None, ("one-bounce-orbital-frequency",))
    cal = calibration()
    trc = Trace()
    trc.premise("appendix: -mu_0 V_0 + Ch_0 k_F J_1(z) = 0 and gamma_0 = Ch_0 k_F^2 T_F/2 - mu_0, z = k_F V_0 T_F",
                sp.Tuple(S.gamma_0, S.z))
    trc.record("solve", "for mu_0 and Ch_0", sp.Tuple(*[sp.Eq(k, v) for k, v in cal.items()]))
    calib = Derived("one-bounce-calibration", "T_V = m/gamma_0 and V_0 fix mu_0 and C h_0",
                    sp.Eq(sp.Matrix([S.mu_0, Ch_0]), sp.Matrix([cal[S.mu_0], cal[Ch_0]])), tuple(trc.steps), None,
                    ("free-speed-exact", "gamma0"))

    from rayleigh_walker.theory.steps.corotating import derive as derive_corot
    cd = derive_corot(model())["corotating-frame"]
    lin = Derived("one-bounce-linearisation", "beyond the paper: s' = A_0 s + A_1 s(t - T_F) about the orbit in the "
                  "co-rotating frame (the pipeline's step; A_0, A_1 in corotating-matrix)", cd.equation, cd.steps, None,
                  ("one-bounce-orbit-balance", "corotating-frame"))
    return {d.label: d for d in (force, free, bal, fr, rr, pref, calib, lin)}


# --- generated code: the recipes (theory.paper_code runs them through the cache) ---------------------------

def calibration_recipe() -> dict:
    """(gamma_0, z, k_F, T_F) -> mu_0 and -> Ch_0 (mpmath): the calibration."""
    cal = calibration()
    args = (S.gamma_0, S.z, S.k_F, S.T_F)
    return {"functions": [(args, cal[S.mu_0], "mpmath", False), (args, cal[Ch_0], "mpmath", False)]}


def orbit_functions_recipe() -> dict:
    """(Omega, *PARAMS) -> kappa(Omega) and (R, Omega, *PARAMS) -> the tangential residual (mpmath): the derived
    frequency relation and radius equation (orbit_relations)."""
    _, freq, radius = orbit_relations()
    return {"functions": [((Omega,) + PARAMS, freq.rhs, "mpmath", False),
                          ((R, Omega) + PARAMS, radius.lhs - radius.rhs, "mpmath", False)]}


def prefactor_recipe() -> dict:
    """(nu, eps) -> a from the short-memory series (numpy)."""
    _, series = short_memory_prefactor()
    return {"functions": [((nu, S.eps), series, "numpy", False)]}


def calibration_functions():
    """Generated (gamma_0, z, k_F, T_F) -> (mu_0, Ch_0) (mpmath), here (uncached: the model's defaults are built
    with SymPy loaded; theory.paper_code gives the same through the cache)."""
    return tuple(sp.lambdify(a, e, modules=m) for a, e, m, _ in calibration_recipe()["functions"])
