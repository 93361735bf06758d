import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from rayleigh_walker.derivations.ledger.stability import jacobian_error, linear_vs_nonlinear, numeric_gamma_m
from rayleigh_walker.numerics.studies import floquet as mono
from rayleigh_walker.theory.steps import hill, linearize, roots
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.models import get as get_model

PM = get_model("rayleigh")           # the paper's model through the generic pipeline

log_gamma = st.floats(min_value=-3, max_value=3, allow_nan=False)


def test_matrix_matches_finite_difference_jacobian_along_orbit():
    assert jacobian_error(Gamma=3.0) < 1e-6
    assert jacobian_error(Gamma=40.0) < 1e-5


def test_linearised_equations_match_paper_and_nonlinear_flow():
    d = linearize.derive(PM)
    assert d["linearized-x"].comparison.agrees and d["linearized-y"].comparison.agrees
    assert d["floquet-matrix"].comparison.agrees
    assert linear_vs_nonlinear(Gamma=2.0) < 1e-4


def test_jacobian_rows_equal_the_eps_series_coefficient():
    """The rows come from the Jacobian along the circle; sympy's series of Eq. (3) with x = cos t + eps x_1,
    y = sin t + eps y_1 must give the same eps^1 term."""
    from rayleigh_walker.theory.paper.dimensionless import derive as derive_model, x, y
    eq3 = derive_model()["rayleigh-dimensionless"].equation
    tau = S.tau
    sub = {x(tau): sp.cos(tau) + S.eps * S.x1(tau), y(tau): sp.sin(tau) + S.eps * S.y1(tau)}
    res = (eq3.lhs - eq3.rhs).subs(sub).doit()
    by_series = res.applyfunc(lambda e: sp.expand(sp.series(e, S.eps, 0, 2).removeO().coeff(S.eps, 1)))
    (rx, ry), _, _ = linearize.rows(PM)
    for a, r in zip(by_series, (rx, ry)):
        assert sp.simplify(sp.expand_trig(a - (r.lhs - r.rhs))) == 0


def test_harmonic_balance_closes_in_every_block_and_gives_the_corotating_polynomial():
    """In the (u, v) basis the rows couple harmonic k + 1 of u only with harmonic k of v: the paper's ansatz
    (k = 0) closes, and so does the next block (k = 1); its polynomial is the co-rotating one."""
    ru, rv, _ = hill._uv_rows(PM, 1)
    tau, mu = S.tau, S.mu
    for k in (0, 1, -1):
        ans = {hill.u_f(tau): hill.U * sp.exp((mu + 2 * sp.I * (k + 1)) * tau),
               hill.v_f(tau): hill.W * sp.exp((mu + 2 * sp.I * k) * tau)}
        for e, shift in ((ru, k + 1), (rv, k)):
            b = sp.expand(sp.powsimp(sp.expand(e.subs(ans).doit().rewrite(sp.exp) * sp.exp(-(mu + 2 * sp.I * shift)
                                                                                           * tau)), combine="exp"))
            assert not sp.simplify(b).has(tau), (k, b)
    from rayleigh_walker.theory.steps import corotating
    d = hill.derive(PM)["characteristic-polynomial"]
    corot = sp.Poly(corotating.characteristic(PM), S.lam).monic().as_expr()
    assert sp.expand(d.equation.lhs - corot) == 0


def test_characteristic_polynomial_factorises_with_the_rotation_root():
    Q = roots.factored(PM)
    assert Q.as_expr() == sp.expand(S.lam**3 + 2 * S.Gamma * S.lam**2 + 4 * S.lam + 4 * S.Gamma)


@settings(max_examples=30, deadline=None)
@given(log_gamma)
def test_cardano_roots_agree_with_numpy_roots(lg):
    g = 10.0**lg
    ex = mono.exact(g)
    roots = np.roots([1, 2 * g, 4, 4 * g])
    # mu = lambda + i for fast and slow-, mu = lambda - i for slow+ (wrapped into (-1, 1])
    ours = np.array([ex["fast"] - 1j, ex["slow+"] + 1j, ex["slow-"] - 1j])
    for r in roots:
        assert np.min(np.abs(ours - r)) < 1e-9 * max(1, g)


@pytest.mark.parametrize("g", [1e-3, 0.05, 0.5, 1.0, 3.0, 10.0, 25.5, 100.0, 400.0, 1000.0])
def test_monodromy_matches_exact_exponents(g):
    r = mono.monodromy(g)
    for m, (re, im) in mono.relative_errors(r).items():
        assert re < 1e-8 and im < 1e-8, (m, re, im)


@pytest.mark.slow
def test_monodromy_accuracy_over_the_whole_range():
    for g in np.logspace(-3, 3, 64):
        r = mono.monodromy(float(g))
        worst = max(max(v) for v in mono.relative_errors(r).values())
        assert worst < 1e-8, (g, worst)


def test_fast_multiplier_far_below_double_underflow():
    r = mono.monodromy(1000.0)
    la = r.log_abs_multipliers["fast"]
    assert la < -6000                                  # rho ~ exp(-2 pi Gamma) ~ 1e-2729
    assert la == pytest.approx(np.pi * mono.exact(1000.0)["fast"].real, rel=1e-10)


@settings(max_examples=12, deadline=None)
@given(log_gamma)
def test_liouville_identity(lg):
    r = mono.monodromy(10.0**lg)
    assert r.liouville_log_det == pytest.approx(r.liouville_expected, rel=1e-10, abs=1e-12)
    assert r.liouville_expected == pytest.approx(-2 * np.pi * 10.0**lg)


@settings(max_examples=12, deadline=None)
@given(log_gamma)
def test_monodromy_neutral_multiplier_is_the_derived_minus_one(lg):
    """The integrated U(pi) has the multiplier exp(pi mu_0) that the derivation gives (mu_0 = i: -1)."""
    r = mono.monodromy(10.0**lg)
    derived = complex(sp.exp(sp.pi * roots.exponents(PM)["neutral"]))
    rho0 = np.exp(np.pi * r.exponents["neutral"])
    assert abs(rho0 - derived) < 1e-10


def test_asymptotic_series_converge_to_exact_roots():
    asym = roots.asymptotics(PM)
    fm = roots.lambdified_exponents(PM, "mpmath")
    for regime, gs in (("large", (100, 1000)), ("small", (0.01, 0.001))):
        errs = []
        for g in gs:
            with mpmath.workdps(50):
                ex = fm(str(g), dps=50)   # a decimal string: the float 0.001 is not 1/1000
                for m in ("fast", "slow+"):
                    lam_ex = ex[m] - 1j if m == "fast" else ex[m] + 1j
                    v = sp.N(asym[regime][m].subs(S.Gamma, sp.Rational(str(g))), 50)
                    lam_as = mpmath.mpc(str(sp.re(v)), str(sp.im(v)))
                    errs.append(float(abs(lam_ex - lam_as) / abs(lam_as)))
        # the truncation error shrinks fast towards the limit
        assert errs[2] < errs[0] and errs[3] < errs[1]
        assert max(errs[2:]) < 1e-9


def test_routh_hurwitz_holds_for_every_gamma():
    conds, holds = roots.routh_hurwitz(PM)
    assert holds


def test_neutral_mode_is_the_phase_shift():
    nm = roots.rotation_mode(PM)
    assert nm["solves"] and nm["multiplier"] == -1


def test_gamma_m_closed_form_against_monodromy_maximiser():
    rate = roots.convergence_rate(PM)
    assert rate["parameter_m"] == 3 * sp.sqrt(2) / 4 and rate["is_max"]
    assert numeric_gamma_m() == pytest.approx(float(rate["parameter_m"]), rel=1e-5)


def test_exponent_lambdas_numpy_and_mpmath_agree():
    g = np.array([0.01, 1.0, 25.5, 300.0])
    npv = roots.lambdified_exponents(PM)(g)
    for i, gi in enumerate(g):
        mpv = roots.lambdified_exponents(PM, "mpmath")(gi)
        for m in mono.MODES:
            assert abs(npv[m][i] - complex(mpv[m])) < 1e-9 * max(1, gi)


def test_sweep_labels_agree_with_labels_followed_by_continuation():
    """The sweep labels each point by matching to the exact roots; follow the modes instead from the first
    point by continuation (each exponent to its nearest neighbour at the next Gamma, on a fine grid) and
    require the same labels everywhere."""
    gam = np.logspace(-1, 2, 60)
    sw = mono.sweep(gam)
    ex = sw["exponents"]
    track = {m: ex[m][0] for m in mono.MODES}
    for i in range(1, gam.size):
        pool = [ex[m][i] for m in mono.MODES]
        for m in mono.MODES:
            nearest = min(pool, key=lambda z: abs(z - track[m]))
            assert nearest == ex[m][i], (gam[i], m)
            track[m] = nearest
