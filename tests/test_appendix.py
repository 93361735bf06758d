import numpy as np
import pytest
import scipy.special
import sympy as sp

from rayleigh_walker.derivations.ledger.foundation import exact_speed_brentq, wave_force_gradient_error
from rayleigh_walker.numerics.studies import onebounce as nob
from rayleigh_walker.theory.paper import printed as paper, propulsion
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.dimensions import is_consistent
from rayleigh_walker.theory.machinery.validation import ParameterError


def test_wave_force_matches_finite_difference_gradient_of_bessel_field():
    assert wave_force_gradient_error(seed=1) < 1e-6


def test_gradient_is_computed_not_written():
    steps = propulsion.derive()["wave-force"].steps
    kinds = [s.kind for s in steps]
    assert kinds[:2] == ["premise", "differentiate"]
    assert steps[0].expr.has(sp.besselj(0, sp.Wild("a")).func)


def test_cubic_expansion_against_scipy_j1():
    ser = propulsion.derive()["wave-force-cubic"].rhs
    pars = {S.C: 1.0, S.h_0: 1.0, S.k_F: 1.0, S.T_F: 1.0}
    f = sp.lambdify(S.V, ser.subs(pars))
    for z in (1e-2, 3e-2, 1e-1):
        exact = scipy.special.j1(z)          # C h0 k_F J1(z) with unit parameters
        # next term of J1 is z^5/384: the truncation error must scale like it
        assert (exact - f(z)) / z**5 == pytest.approx(1 / 384, rel=1e-3)


def test_printed_forms_follow_only_under_missing_kF():
    d = propulsion.derive()
    for lab in ("wave-force", "gamma0", "free-speed"):
        c = d[lab].comparison
        assert not c.agrees and c.relation == "C k_F -> C"
    assert d["propulsion-force"].comparison.agrees


def test_dimensions_derived_consistent_printed_inconsistent():
    d = propulsion.derive()
    for lab in ("wave-force", "gamma0", "free-speed"):
        assert is_consistent(d[lab].equation)[0]
        assert not is_consistent(d[lab].comparison.paper_form)[0]


def test_gamma0_and_free_speed_in_base_parameters():
    d = propulsion.derive()
    assert d["gamma0"].rhs.free_symbols == {S.C, S.h_0, S.k_F, S.T_F, S.mu_0}
    assert d["free-speed"].rhs.free_symbols == {S.C, S.h_0, S.k_F, S.T_F, S.gamma_0}


@pytest.mark.parametrize("z0", [0.1, 0.33, 1.0, 2.5])
def test_exact_free_speed_against_brentq_and_truncation_error(z0):
    kF, TF, Ch0 = 2 * np.pi / paper.LAMBDA_F.si, paper.T_F.si, 2e-6
    V = z0 / (kF * TF)
    mu0 = Ch0 * kF * scipy.special.j1(z0) / V
    v_exact = nob.exact_free_speed(Ch0, 1.0, kF, TF, mu0)
    assert v_exact == pytest.approx(V, rel=1e-10)
    assert v_exact == pytest.approx(exact_speed_brentq(Ch0, kF, TF, mu0), rel=1e-10)
    err = sp.lambdify(S.z, propulsion.truncation_error()[0], modules="mpmath")
    v_tr = nob.truncated_free_speed(Ch0, 1.0, kF, TF, mu0)
    assert v_tr / v_exact - 1 == pytest.approx(float(err(z0)), rel=1e-8, abs=1e-14)


def test_no_walking_state_is_refused():
    with pytest.raises(ParameterError, match="mu_0"):
        nob.exact_free_speed(1e-6, 1.0, 1322.0, 0.025, 1.0)
    with pytest.raises(ParameterError, match="C="):
        nob.exact_free_speed(float("nan"), 1.0, 1322.0, 0.025, 1.0)
