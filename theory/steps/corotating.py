"""Pipeline step 4: the linearisation in the frame that co-rotates with the orbit, which is autonomous.

Premise: r(t) = Rot(s Omega t) q(t) for the orbit of sense s and frequency Omega. Then
r' = Rot(s Omega t)(q' + s Omega J q) and r'' = Rot(s Omega t)(q'' + 2 s Omega J q' - Omega^2 q), and the
delayed position is Rot(s Omega t) Rot(-s Omega d) q(t - d). Rotation equivariance (step 1) takes
Rot(s Omega t) out of a, so the co-rotating equation does not depend on t:

    q'' = a(q, q' + s Omega J q; Rot(-s Omega d) q_d) - 2 s Omega J q' + Omega^2 q.

The orbit is the equilibrium q = (R, 0). With u = q - (R, 0) and the state (u, u'), the linearisation is
u_state' = A_0 u_state (+ A_d u_state(t - d)); its characteristic function is det(lambda I - A_0 -
A_d e^{-lambda d}), a polynomial without a delay. The rotation is the mode u = J q_0 = (0, R), u' = 0:
(A_0 + A_d)(0, R, 0, 0) = 0 identically, so lambda = 0 is a root and (0, R, 0, 0) its eigenvector.
Roots lambda are in the model's time units (the paper's mu = lambda + i for its model, Omega = 1).

A memory model (x'' = a + integral b(x, v, x(t - sigma); sigma) w(sigma) d sigma) is a continuum of delays:
the lagged position is Rot(s Omega t) Rot(-s Omega sigma) q(t - sigma), and its linearisation gives, besides
M_0 and M_1 (which now hold integrals of the b-derivatives), the kernel M_d(sigma) = db/dq_s inside the
integral. The characteristic function is det(lambda^2 I - lambda M_1 - M_0 - K(lambda)) with
K(lambda) = integral_0^oo M_d(sigma) w(sigma) e^{-lambda sigma} d sigma (`memory_matrices`); the rotation
identity holds under the integral sign, point by point in sigma.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.derived import Derived, Trace, is_zero
from rayleigh_walker.theory.models.planar import ModelError, PlanarModel
from rayleigh_walker.theory.steps.symmetry import equivariance

R, V, Omega, lam = S.R, S.V, S.Omega, S.lam
J2 = sp.Matrix([[0, -1], [1, 0]])
q1, q2, p1, p2, qa1, qa2, qd1, qd2 = sp.symbols("q_1 q_2 p_1 p_2 qdd_1 qdd_2 q_d1 q_d2", real=True)
qs1, qs2 = sp.symbols("q_s1 q_s2", real=True)        # co-rotating position a lag sigma ago (memory models)
S.LATEX_NAMES.update({p1: r"\dot q_1", p2: r"\dot q_2", qa1: r"\ddot q_1", qa2: r"\ddot q_2",
                      qd1: r"q_1(t - d)", qd2: r"q_2(t - d)"})


def _rot(angle):
    return sp.Matrix([[sp.cos(angle), -sp.sin(angle)], [sp.sin(angle), sp.cos(angle)]])


def _frame(model: PlanarModel, sense: int) -> dict:
    """The co-rotating substitution, written once: x -> q, v -> q' + s Omega J q."""
    q, p = sp.Matrix([q1, q2]), sp.Matrix([p1, p2])
    return dict(zip(model.position, q)) | dict(zip(model.velocity, p + sense * Omega * J2 * q))


@lru_cache(maxsize=None)
def equation(model: PlanarModel, sense: int):
    """The co-rotating residual q'' - (a(q, q' + s Omega J q; ...) - 2 s Omega J q' + Omega^2 q), in q, q', q'', q_d."""
    equivariance(model)
    q, p = sp.Matrix([q1, q2]), sp.Matrix([p1, p2])
    sub = _frame(model, sense)
    if model.has_delay:
        qd = _rot(-sense * Omega * model.delay) * sp.Matrix([qd1, qd2])
        sub |= dict(zip(model.delayed, qd))
    a = sp.Matrix([e.subs(sub, simultaneous=True) for e in model.acceleration])
    if model.has_memory:
        a += sp.Matrix([sp.Integral(b * model.weight, (model.lag, 0, sp.oo)) for b in memory_integrand(model, sense)])
    return sp.Matrix([qa1, qa2]) - (a - 2 * sense * Omega * J2 * p + Omega**2 * q)


@lru_cache(maxsize=None)
def memory_integrand(model: PlanarModel, sense: int) -> sp.Matrix:
    """b in the co-rotating variables: q, q' + s Omega J q, and q_s -> Rot(-s Omega sigma) (q_s1, q_s2)."""
    sub = _frame(model, sense)
    sub |= dict(zip(model.lagged, _rot(-sense * Omega * model.lag) * sp.Matrix([qs1, qs2])))
    return sp.Matrix([b.subs(sub, simultaneous=True) for b in model.memory])


STEADY = {q1: R, q2: 0, p1: 0, p2: 0, qa1: 0, qa2: 0, qd1: R, qd2: 0, qs1: R, qs2: 0}


@lru_cache(maxsize=None)
def memory_matrices(model: PlanarModel, sense: int):
    """A memory model about q = (R, 0): (L_0, L_1, B_0(sigma), B_1(sigma), M_d(sigma), weight) with R, Omega free:
    M_0 = L_0 + integral B_0 w, M_1 = L_1 + integral B_1 w (L from the local acceleration, B = db/dq and
    db/dq' at the orbit) and the kernel M_d = db/dq_s, all in sigma; and the steady residuals
    (local, integrand): the balances are local + integral of integrand * w."""
    q, p = [q1, q2], [p1, p2]
    xv = sp.Matrix([q1, q2])
    loc = sp.Matrix([e.subs(_frame(model, sense), simultaneous=True) for e in model.acceleration]) \
        - 2 * sense * Omega * J2 * sp.Matrix(p) + Omega**2 * xv
    b = memory_integrand(model, sense)
    at = lambda M: M.subs(STEADY)
    L0, L1 = at(loc.jacobian(q)), at(loc.jacobian(p))
    B0, B1, Md = at(b.jacobian(q)), at(b.jacobian(p)), at(b.jacobian([qs1, qs2]))
    return L0, L1, B0, B1, Md, model.weight, (at(loc), at(b))


def _orbit(model, sense):
    from rayleigh_walker.theory.steps.linearize import _orbit as closed
    return closed(model, sense)


@lru_cache(maxsize=None)
def matrices(model: PlanarModel, sense: int, closed: bool = True):
    """(A_0, A_d, steady residual, orbit) about q = (R, 0): state (u_1, u_2, u_1', u_2'); A_d is zero without a
    delay. In R, Omega and the parameters (V = R Omega); with `closed`, the closed-form orbit is substituted
    where there is one (the derivation's form); without, R and Omega stay free (numbers go in later)."""
    res = equation(model, sense)
    steady = {q1: R, q2: 0, p1: 0, p2: 0, qa1: 0, qa2: 0, qd1: R, qd2: 0}
    orb = _orbit(model, sense) if closed else {}
    # simplify at a closed-form orbit (small entries); elsewhere keep the entries as they come (numbers in later)
    tidy = sp.simplify if orb else (lambda e: e)
    at = lambda M: M.subs(steady).subs(orb).applyfunc(tidy)
    M2 = at(res.jacobian([qa1, qa2]))
    if M2 != sp.eye(2):
        raise RuntimeError(f"co-rotating equation of {model.name} is not solved for q''")
    M0, M1, Md = (at(-res.jacobian(v)) for v in ([q1, q2], [p1, p2], [qd1, qd2]))
    Z, I = sp.zeros(2), sp.eye(2)
    A0 = sp.Matrix(sp.BlockMatrix([[Z, I], [M0, M1]]))
    Ad = sp.Matrix(sp.BlockMatrix([[Z, Z], [Md, Z]]))
    return A0, Ad, at(res), orb


M0s = sp.Matrix(2, 2, sp.symbols("m0_11 m0_12 m0_21 m0_22"))
M1s = sp.Matrix(2, 2, sp.symbols("m1_11 m1_12 m1_21 m1_22"))
Mds = sp.Matrix(2, 2, sp.symbols("md_11 md_12 md_21 md_22"))


def _generic_det(delay=None, memory: bool = False):
    """det(lambda^2 I - lambda M_1 - M_0 - M_d e^{-lambda d}) in the entries of M_0, M_1, M_d: equal to
    det(lambda I - A_0 - A_d e^{-lambda d}) for A_0 = [[0, I], [M_0, M_1]], A_d = [[0, 0], [M_d, 0]]. A memory
    model: M_d e^{-lambda d} is replaced by K(lambda), entries md_ij standing for the integrals."""
    if memory:
        M = lam**2 * sp.eye(2) - lam * M1s - M0s - Mds
    else:
        M = lam**2 * sp.eye(2) - lam * M1s - M0s - (Mds * sp.exp(-lam * delay) if delay is not None else sp.zeros(2))
    return sp.expand(M.det())


@lru_cache(maxsize=None)
def characteristic_in_entries(model: PlanarModel, sense: int = 1, closed: bool = True):
    """(P in the entries m0_ij, m1_ij, md_ij, {entry symbol: its expression}): the characteristic function
    without multiplying out the entries (compact for any model; numbers go in entry by entry)."""
    if model.has_memory:
        L0, L1, B0, B1, Md, w, _ = memory_matrices(model, sense)
        lg = model.lag
        I = lambda M: M.applyfunc(lambda e: sp.Integral(e * w, (lg, 0, sp.oo)) if e != 0 else sp.S.Zero)
        K = Md.applyfunc(lambda e: sp.Integral(e * w * sp.exp(-lam * lg), (lg, 0, sp.oo)) if e != 0 else sp.S.Zero)
        return _generic_det(memory=True), _entries(((M0s, L0 + I(B0)), (M1s, L1 + I(B1)), (Mds, K)))
    A0, Ad, _, _ = matrices(model, sense, closed)
    sub = _entries(((M0s, A0[2:, :2]), (M1s, A0[2:, 2:]), (Mds, Ad[2:, :2])))
    return _generic_det(model.delay if model.has_delay else None), sub


def _entries(pairs) -> dict:
    """{entry symbol: its expression} for (symbol matrix, 2x2 block) pairs."""
    return {Ms[i, j]: blk[i, j] for Ms, blk in pairs for i in range(2) for j in range(2)}


@lru_cache(maxsize=None)
def characteristic(model: PlanarModel, sense: int = 1):
    """det(lambda I - A_0 - A_d e^{-lambda d}), multiplied out (a polynomial in lambda without a delay).

    At a closed-form orbit this is explicit in the parameters; otherwise it is in R, Omega and can be large:
    numerics use `characteristic_in_entries`."""
    P, sub = characteristic_in_entries(model, sense)
    return sp.expand(P.subs(sub))


def rotation_vector(model: PlanarModel, sense: int = 1) -> sp.Matrix:
    """The rotation mode (u, u') = (J q_0, 0) = (0, R, 0, 0), at the closed-form orbit where there is one."""
    orb = _orbit(model, sense)
    return sp.Matrix([0, orb.get(R, R), 0, 0])


def _zero_at_points(e, model) -> bool:
    """e == 0: SymPy's simplification, else (Bessel derivatives that it leaves as J_0, J_1, J_2 of one
    argument) exact recurrence J_2 = 2 J_1/z - J_0 and, failing that, 12 random points at 30 digits."""
    if is_zero(e):
        return True
    e2 = sp.expand(e.replace(lambda f: isinstance(f, sp.besselj) and f.args[0] == 2,
                             lambda f: 2 * sp.besselj(1, f.args[1]) / f.args[1] - sp.besselj(0, f.args[1])))
    if is_zero(e2):
        return True
    import random
    rng = random.Random(1)
    syms = sorted(e.free_symbols, key=str)
    for _ in range(12):
        vals = {s_: sp.Float(rng.uniform(0.3, 2.0), 30) for s_ in syms}
        v = complex(sp.N(e.subs(vals), 30))
        if abs(v) > 1e-20:
            return False
    return True


def memory_rotation_identity(model: PlanarModel, sense: int = 1):
    """The rotation identity of a memory model under the integral sign: the 2-vector
    (B_0 + M_d)(0, R) - J b at the orbit, in sigma (zero for every sigma when b is equivariant), and the
    local part L_0 (0, R) - J a_local; both vanish, so the rotation (0, R) solves the linearisation at
    lambda = 0 whenever the balances (local + integral of b w) hold."""
    L0, _, B0, _, Md, _, (loc, b) = memory_matrices(model, sense)
    e = sp.Matrix([0, R])
    return (B0 + Md) * e - J2 * b, L0 * e - J2 * loc


@lru_cache(maxsize=None)
def rotation_is_null(model: PlanarModel, sense: int = 1) -> bool:
    """(A_0 + A_d)(0, R, 0, 0) = 0 on the orbit.

    Rotating q, q' and q_d together rotates the co-rotating right-hand side F (equivariance), so the
    derivative of F(Rot(phi) q_0, 0, Rot(phi) q_0) at phi = 0 gives the identity, for every R and Omega,
    (A_0 + A_d)(0, R, 0, 0) = (0, 0, J F_0), F_0 = (radial, tangential) balance; on the orbit F_0 = 0.
    A memory model: the same identity under the integral sign (`memory_rotation_identity`); its orbits are
    numeric, and F_0 = 0 is what they solve."""
    if model.has_memory:
        inner, local = memory_rotation_identity(model, sense)
        return all(_zero_at_points(e, model) for e in list(inner) + list(local))
    A0, Ad, steady, orb = matrices(model, sense)
    v = (A0 + Ad) * rotation_vector(model, sense)
    F0 = -steady                                  # the right-hand side at the equilibrium
    target = sp.Matrix([0, 0, *(J2 * F0)])
    identity = all(is_zero(e) for e in (v - target).subs(V, R * Omega))
    on_orbit = all(is_zero(e) for e in F0) if orb else True    # numeric orbits: F_0 = 0 is what they solve
    return identity and on_orbit


@lru_cache(maxsize=None)
def derive(model: PlanarModel, sense: int = 1) -> dict[str, Derived]:
    """'corotating-frame' (the autonomous equation), 'corotating-matrix' (A_0, A_d) and
    'corotating-characteristic' (det(lambda I - ...), with the rotation root lambda = 0)."""
    tr = Trace()
    tr.premise(f"model {model.name}, orbit of sense {sense:+d}: r(t) = Rot(s Omega t) q(t); residual times "
               "Rot(-s Omega t) (equivariance takes the rotation out of a)", sp.Tuple(q1, q2))
    res = tr.record("substitute", "q'' = a(q, q' + s Omega J q) - 2 s Omega J q' + Omega^2 q"
                    + (", q_d -> Rot(-s Omega d) q(t - d)" if model.has_delay else ""), equation(model, sense))
    eq = sp.Eq(sp.Matrix([qa1, qa2]), sp.Matrix([qa1, qa2]) - res)
    frame = tr.done("corotating-frame", f"{model.name}: the equation in the frame co-rotating with the orbit "
                    "(autonomous)", eq, premises=("rotation-equivariance",))
    if model.has_memory:
        return {d.label: d for d in (frame, *_memory_derive(model, sense, tr))}
    A0, Ad, steady, orb = matrices(model, sense)
    tr2 = Trace(list(tr.steps))
    tr2.record("linearise", "q = (R, 0) + u, state (u_1, u_2, u_1', u_2'): u' = A_0 u" +
               (" + A_d u(t - d)" if model.has_delay else "") + (f", at {sp.sstr(orb)}" if orb else ""),
               sp.Tuple(A0, Ad) if model.has_delay else A0)
    mat = tr2.done("corotating-matrix", f"{model.name}: the co-rotating linearisation A_0"
                   + (", A_d" if model.has_delay else ""), sp.Eq(sp.MatrixSymbol("A_0", 4, 4), A0, evaluate=False),
                   premises=("corotating-frame", "circular-orbit"))
    tr3 = Trace(list(tr2.steps))
    null = rotation_is_null(model, sense)
    tr3.record("check", "(A_0 + A_d)(0, R, 0, 0) = (0, 0, J F_0) for every (R, Omega) (equivariance), F_0 = the "
               f"balances, which vanish on the orbit: the rotation J q_0 is a null vector: {null}",
               rotation_vector(model, sense))
    if not null:
        raise RuntimeError(f"the rotation of {model.name} is not a null vector of the co-rotating linearisation")
    closed = bool(orb)
    P = tr3.apply("expand", "det(lambda I - A_0" + (" - A_d e^{-lambda d})" if model.has_delay else ")")
                  + ("" if closed else " = det(lambda^2 I - lambda M_1 - M_0" + (" - M_d e^{-lambda d}" if model.has_delay
                                                                                 else "") + "), M the blocks of A_0"),
                  lambda _: characteristic(model, sense) if closed else characteristic_in_entries(model, sense)[0],
                  None)
    if not model.has_delay and closed:
        zero = is_zero(P.subs(lam, 0))
        tr3.record("check", f"lambda = 0 is a root (P(0) = 0): {zero}", P.subs(lam, 0))
        P = sp.collect(P, lam)
    char = tr3.done("corotating-characteristic", f"{model.name}: characteristic "
                    + ("function" if model.has_delay else "polynomial") + " of the co-rotating linearisation",
                    sp.Eq(sp.Symbol("P"), P), premises=("corotating-matrix",))
    return {d.label: d for d in (frame, mat, char)}


@lru_cache(maxsize=None)
def lambdified_coefficients(model: PlanarModel, sense: int = 1):
    """(R, Omega, *parameters) -> the coefficients of the characteristic polynomial, highest first (mpmath),
    through the entries of the co-rotating blocks (an ODE model)."""
    P, sub = characteristic_in_entries(model, sense, closed=False)
    entries = sorted(sub, key=str)
    args = (R, Omega) + model.symbols
    ent = sp.lambdify(args, [sub[e] for e in entries], modules="mpmath", cse=True)
    coef = sp.lambdify(entries, sp.Poly(P, lam).all_coeffs(), modules="mpmath")
    return lambda *a: coef(*ent(*a))


def _memory_derive(model: PlanarModel, sense: int, tr: Trace):
    """'corotating-matrix' and 'corotating-characteristic' of a memory model (see the module docstring)."""
    L0, L1, B0, B1, Md, w, _ = memory_matrices(model, sense)
    tr2 = Trace(list(tr.steps))
    tr2.record("linearise", "q = (R, 0) + u, q_s = (R, 0) + u(t - sigma): u'' = M_1 u' + M_0 u + integral M_d(sigma) "
               "w(sigma) u(t - sigma) d sigma; M_0 = L_0 + integral B_0 w, M_1 = L_1 + integral B_1 w",
               sp.Tuple(L0, L1, B0, B1))
    mat = tr2.done("corotating-matrix", f"{model.name}: the co-rotating linearisation, memory kernel M_d(sigma)",
                   sp.Eq(sp.MatrixSymbol("M_d", *Md.shape), Md, evaluate=False), premises=("corotating-frame", "circular-orbit"))
    tr3 = Trace(list(tr2.steps))
    inner, local = memory_rotation_identity(model, sense)
    null = rotation_is_null(model, sense)
    tr3.record("check", "(B_0(sigma) + M_d(sigma)) (0, R) = J b(sigma) for every sigma and L_0 (0, R) = J a_local "
               "(equivariance, under the integral sign): with the balances, (0, R) solves the linearisation at "
               f"lambda = 0: {null}", sp.Tuple(*inner, *local))
    if not null:
        raise RuntimeError(f"the rotation of {model.name} is not a null vector of the co-rotating linearisation")
    P, sub = characteristic_in_entries(model, sense)
    P = tr3.apply("expand", "det(lambda^2 I - lambda M_1 - M_0 - K(lambda)), K(lambda) = integral_0^oo M_d(sigma) "
                  "w(sigma) e^{-lambda sigma} d sigma (entries md_ij)", lambda _: P, None)
    tr3.record("substitute", "the entries: m0_ij, m1_ij (with integrals of B_0, B_1) and md_ij = K_ij(lambda)",
               sp.Tuple(*[sp.Eq(k, v) for k, v in sorted(sub.items(), key=lambda kv: str(kv[0])) if v != 0]))
    char = tr3.done("corotating-characteristic", f"{model.name}: characteristic function of the co-rotating "
                    "linearisation (memory integrals)", sp.Eq(sp.Symbol("P"), P), premises=("corotating-matrix",))
    return mat, char



def matrices_recipe(model: PlanarModel, sense: int = 1, backend: str = "numpy") -> dict:
    """(R, Omega, *parameters) -> A_0 and -> A_d as nested lists (numpy with scipy's special functions, or
    mpmath), for theory.compiled."""
    mods = "mpmath" if backend == "mpmath" else ["numpy", "scipy"]
    A0, Ad, _, _ = matrices(model, sense, closed=False)
    args = (S.R, S.Omega) + model.symbols
    return {"functions": [(args, A0.tolist(), mods, True), (args, Ad.tolist(), mods, True)]}


@lru_cache(maxsize=None)
def exponential_weight(model: PlanarModel):
    """(alpha, c) with the memory weight w(sigma) = c e^{-alpha sigma}, alpha > 0: the form whose integrals over
    [0, oo) of a periodic integrand reduce exactly to one period. ModelError, naming the weight, otherwise: a
    weight of another form, or one whose integral diverges (alpha not positive)."""
    if not model.has_memory:
        raise ModelError(f"model {model.name!r} has no memory term")
    w, sig = model.weight, model.lag
    if not w.has(sig):
        raise ModelError(f"weight={w}: its integral over the lag {sig} in [0, oo) diverges; allowed: c exp(-alpha "
                         f"{sig}) with alpha > 0")
    rate = sp.simplify(-sp.diff(w, sig) / w)
    if rate.has(sig):
        raise ModelError(f"weight={w}: not of the form c exp(-alpha {sig}); allowed: an exponential weight")
    coef = sp.simplify(w * sp.exp(rate * sig))
    at = {s: v for s, v in model.parameters.items()}
    if rate.is_positive is False or not float(rate.subs(at)) > 0:
        raise ModelError(f"weight={w}: its integral over the lag {sig} in [0, oo) diverges (decay rate {rate} is not "
                         "positive); allowed: c exp(-alpha sigma) with alpha > 0")
    return rate, coef
