import numpy as np
import pytest
import sympy as sp

from rayleigh_walker.derivations.ledger.foundation import attractor_radius, circle_drift, energy_balance_error
from rayleigh_walker.theory.steps import circular, energy
from rayleigh_walker.theory.models import get as get_model

PM = get_model("rayleigh")           # the paper's model through the generic pipeline


def test_energy_balance_matches_ode_solution():
    assert energy.derive(PM)["energy-balance"].comparison.agrees
    assert energy_balance_error(Gamma=2.0) < 1e-6
    assert energy_balance_error(Gamma=0.1, initial=(0.2, 0.1, 0.0, 0.0)) < 1e-6


def test_fixed_points_and_equipartition():
    fps = energy.fixed_points(PM)
    assert [(int(p["v"]), p["stable"]) for p in fps] == [(0, False), (1, True)]
    eq = energy.equipartition(PM)
    assert eq["E_k"] == eq["E_p"] == sp.Rational(1, 2)


def test_circular_orbit_both_senses_derived():
    d = circular.derive(PM)["circular-orbit"]
    assert d.comparison.agrees
    sols = [s for s in d.steps if s.kind == "solve"]
    assert len(sols) == 2
    assert sorted(tuple(o) for o in d.rhs) == [(-1, 1, 1, 1), (1, 1, 1, 1)]


@pytest.mark.parametrize("sense", [1, -1])
def test_circular_orbit_survives_many_periods(sense):
    assert circle_drift(Gamma=3.0, periods=50, sense=sense) < 1e-8


def test_attractor_reached_from_far_off():
    r, v = attractor_radius(Gamma=1.0)
    assert abs(r - 1) < 1e-6 and abs(v - 1) < 1e-6
