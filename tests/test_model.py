import numpy as np
import pytest
import sympy as sp

from rayleigh_walker.derivations.ledger.foundation import reduction_error
from rayleigh_walker.theory.paper import dimensionless as model, printed as paper
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.machinery.validation import ParameterError


def test_reduction_produces_gamma_from_the_friction_coefficient():
    d = model.derive()
    g = d["gamma-definition"]
    ident = [s for s in g.steps if s.kind == "identify"]
    assert ident and sp.simplify(ident[-1].expr - 1 / (S.omega * S.T_V)) == 0
    assert g.comparison.agrees
    # the premise does not contain Gamma: it is produced, not assumed
    assert not d["rayleigh-dimensional"].equation.has(S.Gamma)


def test_dimensionless_equation_matches_printed_eq3():
    assert model.derive()["rayleigh-dimensionless"].comparison.agrees


def test_dimensional_equation_is_dimensionally_consistent_and_the_check_can_fail():
    from rayleigh_walker.theory.machinery.dimensions import is_consistent
    prem = model.dimensional_premise()
    ok, why = is_consistent(prem, model.DIMS)
    assert ok and "length" in why
    # the same equation with omega instead of omega^2 in the spring term must be refused
    broken = sp.Eq(prem.lhs, prem.rhs.subs(S.omega**2, S.omega), evaluate=False)
    assert not is_consistent(broken, model.DIMS)[0]
    # and a friction term without 1/T_V
    broken = sp.Eq(prem.lhs, prem.rhs.subs(S.T_V, 1), evaluate=False)
    assert not is_consistent(broken, model.DIMS)[0]


def test_parameters_round_trip_and_paper_defaults():
    p = model.Parameters()
    assert p.Gamma == pytest.approx(paper.GAMMA_EXPERIMENT.value)
    assert p.omega * p.T_V * p.Gamma == pytest.approx(1.0)
    q = model.Parameters(omega=p.omega, T_V=p.T_V, V_0=p.V_0)
    assert q.Gamma == pytest.approx(p.Gamma)
    d = p.to_dimensionless(t=3.0, r=0.01, v=0.02)
    back = p.to_physical(**d)
    assert back == pytest.approx({"t": 3.0, "r": 0.01, "v": 0.02})
    assert p.R == pytest.approx(p.V_0 / p.omega)


@pytest.mark.parametrize("kw", [dict(V_0=-1.0), dict(T_V=0.0), dict(omega=float("nan")), dict(omega=float("inf")),
                                dict(V_0="fast"), dict(Gamma_value=-2.0), dict(lambda_F=True)])
def test_parameters_refuse_non_physical_values(kw):
    with pytest.raises(ParameterError) as err:
        model.Parameters(**kw)
    msg = str(err.value)
    assert "\n" not in msg and "allowed" in msg


def test_dimensional_and_dimensionless_integrations_agree():
    assert reduction_error(Gamma=2.5) < 1e-7
    assert reduction_error(Gamma=0.3) < 1e-7
