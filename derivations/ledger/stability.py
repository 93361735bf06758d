"""Ledger entries of the linear stability of the circular orbit (Sec. III D, Fig. 6(c,d))."""
from __future__ import annotations

import numpy as np
import scipy.optimize
import sympy as sp
from scipy.integrate import solve_ivp

from rayleigh_walker.numerics.studies import floquet as mono
from rayleigh_walker.numerics.studies import rayleigh as ode
from rayleigh_walker.numerics.studies.rayleigh import paper_rhs
from rayleigh_walker.theory.steps import hill, linearize, roots
from rayleigh_walker.theory.paper import printed as paper
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.models import get as get_model
from rayleigh_walker.theory.machinery.derived import show

from rayleigh_walker.derivations.ledger.claims import Outcome, claim, relative
from rayleigh_walker.derivations.ledger.foundation import gamma_m_tolerance
from rayleigh_walker.derivations.ledger.verdicts import Check, against, exact

GAMMA_EXP = paper.GAMMA_EXPERIMENT.value          # the paper's experimental Gamma (Fig. 2(b), 6)
PM = get_model("rayleigh")                         # the paper's model, through the generic pipeline


def jacobian_error(Gamma=3.0, n=16, step=1e-6) -> float:
    """Max |A(t) - finite-difference Jacobian of Eq. (3)'s right-hand side along the orbit|."""
    f = paper_rhs()
    A0 = linearize.lambdified_matrix(PM)
    A = lambda t, g: A0(t, 1.0, 1.0, g)
    worst = 0.0
    for t in np.linspace(0, np.pi, n, endpoint=False):
        z0 = np.array([np.cos(t), -np.sin(t), np.sin(t), np.cos(t)])
        J = np.empty((4, 4))
        for j in range(4):
            e = np.zeros(4)
            e[j] = step
            J[:, j] = (np.array(f(*(z0 + e), Gamma), float) - np.array(f(*(z0 - e), Gamma), float)) / (2 * step)
        worst = max(worst, float(np.max(np.abs(J - A(t, Gamma)))))
    return worst


def linear_vs_nonlinear(Gamma=2.0, eps=1e-6, t_max=10.0) -> float:
    """(nonlinear - orbit)/eps against the solution of Z' = A Z: max difference over [0, t_max]."""
    A0 = linearize.lambdified_matrix(PM)
    A = lambda t, g: A0(t, 1.0, 1.0, g)
    z1 = np.array([0.3, -0.2, 0.1, 0.5])
    orbit = lambda t: np.array([np.cos(t), -np.sin(t), np.sin(t), np.cos(t)])
    nl = ode.integrate(Gamma, orbit(0) + eps * z1, t_max, rtol=1e-13, atol=1e-15)
    lin = solve_ivp(lambda t, z: A(t, Gamma) @ z, (0, t_max), z1, method="DOP853", rtol=1e-12, atol=1e-14,
                    dense_output=True)
    t = np.linspace(0, t_max, 200)
    diff = (nl.sol(t) - orbit(t)) / eps - lin.sol(t)
    return float(np.max(np.abs(diff)))


def _monodromy_error(gamma, mode, part):
    r = mono.monodromy(gamma)
    e = mono.relative_errors(r)[mode]
    return e[0] if part == "re" else e[1]


def numeric_gamma_m() -> float:
    """Gamma maximising the slowest non-neutral decay rate, from the monodromy alone."""
    def slow_rate(g):
        r = mono.monodromy(g)
        return min(-r.exponents[m].real for m in ("fast", "slow+", "slow-"))
    res = scipy.optimize.minimize_scalar(lambda lg: -slow_rate(np.exp(lg)), bounds=(np.log(0.3), np.log(5.0)),
                                         method="bounded", options={"xatol": 1e-9})
    return float(np.exp(res.x))

@claim("linearized-equations", "Eq. (5)", "x_1'' + Gamma x_1' + x_1 = Gamma(y_1' sin 2t + x_1' cos 2t), "
       "y_1'' + Gamma y_1' + y_1 = Gamma(x_1' sin 2t - y_1' cos 2t)")
def _linearized():
    d = linearize.derive(PM)
    parts = tuple(exact(f"Eq. (5), {k[-1]} row", d[k].comparison.agrees, d[k].comparison.detail)
                  for k in ("linearized-x", "linearized-y"))
    ok = all(p.holds for p in parts)
    reason = ("derived by the eps-expansion of Eq. (3): " + "; ".join(show(d[k].equation) for k in
              ("linearized-x", "linearized-y")) + f" ({'identical to' if ok else 'differs from'} the printed Eq. (5))")
    err = linear_vs_nonlinear()
    return Outcome(None, parts, reason,
                   (Check("(nonlinear - orbit)/eps against the linear solution, eps = 1e-6, Gamma = 2 (max abs.)",
                          err, 1e-4),),
                   numbers={"linear_check": err},
                   summary=f"The eps-expansion of Eq. (3) {'gives' if ok else 'does not give'} the printed Eq. (5).")


@claim("floquet-matrix", "Eq. (6)", "A(t) with state (x_1, x_1', y_1, y_1'), pi-periodic")
def _matrix():
    d = linearize.derive(PM)["floquet-matrix"]
    periodic = linearize.is_periodic(PM)
    parts = (exact("A(t) entrywise as printed", d.comparison.agrees, d.comparison.detail),
             exact("A(t + pi) = A(t)", periodic))
    err = jacobian_error()
    return Outcome(None, parts,
                   f"derived A(t) is {d.comparison.detail} with the printed matrix; A(t + pi) = A(t) "
                   f"{'shown' if periodic else 'not shown'} symbolically",
                   (Check("A(t) against a central-difference Jacobian of Eq. (3) along the orbit (max abs.)",
                          err, 1e-6),),
                   numbers={"jacobian_check": err},
                   summary="The Jacobian of Eq. (3) along the circle "
                           + ("is the printed A(t)." if d.comparison.agrees else "differs from the printed A(t)."))


@claim("floquet-fs", "Sec. III D, Eq. for 2 pi f_s; Fig. 6 caption", "2 pi f_s = 1 + 2 Gamma i, i.e. mu_s ~ -2 Gamma + i; "
       f"value of Re mu_s at Gamma = {paper.GAMMA_EXPERIMENT.text}", -2 * GAMMA_EXP)
def _fs():
    ex = mono.exact(GAMMA_EXP)["fast"]
    asym = roots.asymptotics(PM)["large"]["fast"]
    lead = sp.limit(asym / S.Gamma, S.Gamma, sp.oo)
    # Im mu_s = 1 exactly when lambda_s is real: Q has one real root and a pair for every Gamma > 0 (its
    # discriminant term keeps its sign: Sturm count, theory.steps.roots)
    im_exact = roots.one_real_and_a_pair(PM)
    parts = (exact("Re mu_s ~ -2 Gamma as Gamma -> oo", lead == -2, f"derived lambda_s = {sp.sstr(asym)}"),
             exact("Im mu_s = 1 (2 pi f_s = 1 + i |Re mu_s|)", im_exact))
    rel = relative(ex.real, -2 * GAMMA_EXP)
    reason = (f"exact Re mu_s = {ex.real:.6f} at Gamma = {GAMMA_EXP:g} ({rel:.1e} from -2 Gamma); Im mu_s = "
              f"{ex.imag:g}; derived expansion lambda_s = {sp.sstr(asym)}"
              + (f": the paper keeps its leading term {sp.sstr(lead)} Gamma" if lead == -2 else
                 f": its leading term {sp.sstr(lead)} Gamma is not the printed -2 Gamma"))
    err = _monodromy_error(GAMMA_EXP, "fast", "re")
    return Outcome(ex.real, parts, reason,
                   (Check(f"monodromy Re mu_s against the exact root at Gamma = {GAMMA_EXP:g} (rel.)", err, 1e-8),),
                   numbers={"Re_mu_s": ex.real, "relative_to_leading": rel},
                   summary=f"The fast exponent is mu_s = {sp.sstr(asym)} + i for large Gamma "
                           f"({ex.real:.4f} + i at Gamma = {GAMMA_EXP:g}).")


@claim("floquet-f0", "Sec. III D, 2 pi f_0 = 1", "a neutral exponent mu_0 = i (rotation invariance)", 1.0)
def _f0():
    nm = roots.rotation_mode(PM)
    ex = mono.exact(GAMMA_EXP)["neutral"]
    r = mono.monodromy(GAMMA_EXP)
    neutral = roots.exponents(PM)["neutral"]
    parts = (exact("lambda = 0 is a root for every Gamma",
                   sp.expand(hill.derive(PM)["characteristic-polynomial"].equation.lhs.subs(S.lam, 0)) == 0),
             exact("mu_0 = i, multiplier -1", sp.simplify(neutral - sp.I) == 0 and nm["multiplier"] == -1),
             exact("its mode is the rotation (a phase shift along the orbit)", nm["solves"]))
    reason = (f"lambda = 0 is a root of the characteristic polynomial for every Gamma: mu_0 = "
              f"{sp.sstr(neutral).replace('I', 'i')}, "
              f"multiplier {nm['multiplier']}; its mode (x_1, y_1) = {nm['mode']} is d/dpsi of the orbit "
              f"(a phase shift along it); monodromy at Gamma = {GAMMA_EXP:g}: mu_0 = {r.exponents['neutral']:.3e}")
    dev = abs(r.exponents["neutral"].real) + abs(r.exponents["neutral"].imag - 1)
    return Outcome(ex.imag, parts, reason,
                   (Check(f"|Re mu_0| + |Im mu_0 - 1| from the monodromy at Gamma = {GAMMA_EXP:g}", dev, 1e-10),),
                   numbers={"monodromy_deviation": dev},
                   summary=f"The rotation gives the exponent mu_0 = {sp.sstr(neutral).replace('I', 'i')} for "
                           "every Gamma.")


@claim("floquet-f1", "Sec. III D, 2 pi f_1^+- = 1 +- sqrt 2; Fig. 6(a)", "f_1^+ = 1 + sqrt 2 (frequency of x(t) in units "
       f"of the orbital frequency), value at Gamma = {paper.GAMMA_EXPERIMENT.text}", 1 + np.sqrt(2))
def _f1():
    freqs = roots.x_frequencies(PM, "mpmath")(GAMMA_EXP)
    f_plus, f_minus = float(freqs["slow+"]), float(freqs["slow-"])
    asym = roots.asymptotics(PM)["large"]["slow+"]
    lim = sp.limit(sp.im(asym), S.Gamma, sp.oo)
    parts = (exact("f_1^+ -> 1 + sqrt 2 as Gamma -> oo", sp.simplify(1 + lim - (1 + sp.sqrt(2))) == 0),
             exact("f_1^- -> sqrt 2 - 1 as Gamma -> oo", sp.simplify(sp.Abs(1 - lim) - (sp.sqrt(2) - 1)) == 0))
    rel = relative(f_plus, 1 + np.sqrt(2))
    reason = (f"derived lambda_+ = {sp.sstr(asym)}: Im lambda_+ -> {sp.sstr(lim)}; exact at Gamma = {GAMMA_EXP:g}: "
              f"f_1^+ = {f_plus:.6f}, f_1^- = {f_minus:.6f} (limits {1 + np.sqrt(2):.6f}, {np.sqrt(2) - 1:.6f}; "
              f"rel. diff. {rel:.1e}), the O(1/Gamma^2) frequency shift; the decay is 1/(2 Gamma)")
    err = _monodromy_error(GAMMA_EXP, "slow+", "im")
    return Outcome(f_plus, parts, reason,
                   (Check(f"monodromy Im mu_slow+ against the exact root at Gamma = {GAMMA_EXP:g} (rel.)", err, 1e-8),),
                   numbers={"f1_plus": f_plus, "f1_minus": f_minus},
                   summary=f"f_1^+- -> 1 +- sqrt 2 as Gamma -> oo; at Gamma = {GAMMA_EXP:g} they are {f_plus:.4f} "
                           f"and {f_minus:.4f}.")


@claim("floquet-stability", "Sec. III D, Fig. 6(c)", "f_s always stable; f_1^+- stable and asymptotically neutral; "
       "the fourth exponent neutral, where 'the linear approach reaches its limit'")
def _stability():
    conds, holds = roots.routh_hurwitz(PM)
    Q = roots.factored(PM)
    simple_zero = bool(sp.ask(sp.Q.nonzero(Q.coeff_monomial(1)), sp.Q.positive(S.Gamma)))
    nm = roots.rotation_mode(PM)
    asym = roots.asymptotics(PM)["large"]["slow+"]
    neutral_limit = sp.limit(sp.re(asym), S.Gamma, sp.oo) == 0
    gam = np.logspace(-3, 3, 25)
    sw = mono.sweep(gam)
    worst = max(float(np.max(sw["exponents"][m].real)) for m in ("fast", "slow+", "slow-"))
    decides = holds and simple_zero and nm["solves"]
    parts = (exact("mu_s stable for every Gamma", holds),
             exact("f_1^+- stable and asymptotically neutral", holds and neutral_limit),
             exact("the fourth exponent neutral", nm["solves"]),
             exact("the linear approach cannot decide the stability", not decides))
    reason = ("Routh-Hurwitz on Q(lambda): " + ", ".join(f"{k}: {sp.sstr(v)}" for k, v in conds.items())
              + f" {'hold' if holds else 'do not all hold'} for every Gamma > 0; Re lambda_+ -> "
              f"{sp.sstr(sp.limit(sp.re(asym), S.Gamma, sp.oo))} as Gamma -> oo; lambda = 0 is "
              f"{'a simple' if simple_zero else 'a multiple'} root and its mode "
              f"{'is' if nm['solves'] else 'is not'} the phase shift along the orbit. "
              + ("So the linear analysis does establish orbital asymptotic stability: the only neutral mode is the "
                 "rotation, which a limit cycle always has" if decides else
                 "So the linear analysis leaves the stability undecided"))
    return Outcome(worst, parts, reason,
                   (Check("largest Re mu of the non-neutral modes from the monodromy over 25 Gamma in [1e-3, 1e3] "
                          "(must be < 0; reported as max(0, value))", max(0.0, worst), 0.0),),
                   numbers={"worst_re_mu": worst},
                   summary=("Routh-Hurwitz holds for every Gamma and the only neutral mode is the rotation, so the "
                            "linear analysis decides orbital stability" if decides else
                            "The linear analysis leaves orbital stability undecided") + ".")


@claim("gamma-m-linear", "Sec. III B, Fig. 4", f"convergence is fastest at Gamma_m = {paper.GAMMA_M.text}", paper.GAMMA_M)
def _gamma_m():
    rate = roots.convergence_rate(PM)
    gm = float(rate["parameter_m"])
    num = numeric_gamma_m()
    part = against("Gamma_m of the slowest linear decay rate", gm, paper.GAMMA_M, gamma_m_tolerance())
    reason = (f"slowest non-neutral linear decay rate b(Gamma) peaks at Gamma_m = {sp.sstr(rate['parameter_m'])} = {gm:.4f} "
              f"with b = {sp.sstr(rate['b_max'])} (T_R/T_c = 2 pi b = {2 * np.pi * float(rate['b_max']):.3f}); "
              f"{relative(gm, paper.GAMMA_M.value):.0%} from the paper's {paper.GAMMA_M.text}, "
              f"{'inside' if part.holds else 'outside'} its +- {part.tolerance.value:.3f}, which came from fits of "
              "transients (see gamma-m-transient)")
    return Outcome(gm, (part,), reason,
                   (Check("maximiser of the monodromy's slowest rate (bounded scalar search) against the closed form "
                          "(rel.)", relative(num, gm), 1e-5),),
                   numbers={"Gamma_m": gm, "b_max": float(rate["b_max"]),
                            "relative_below": relative(gm, paper.GAMMA_M.value)},
                   summary=f"The slowest linear decay rate peaks at Gamma_m = {sp.sstr(rate['parameter_m'])} = {gm:.3f}, "
                           f"not {paper.GAMMA_M.text}." if not part.holds else
                           f"The slowest linear decay rate peaks at Gamma_m = {gm:.3f}, as printed.")
