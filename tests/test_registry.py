from rayleigh_walker.derivations.report.equations import all_equations
from rayleigh_walker.theory import registry


def test_parallel_and_serial_derivations_agree():
    par = all_equations()                      # the independent derivations on a second process
    ser = all_equations(executor=None)
    assert [d.label for d in par] == [d.label for d in ser]
    assert all(p.equation == s.equation and p.paper == s.paper for p, s in zip(par, ser))
    assert all(len(p.steps) == len(s.steps) for p, s in zip(par, ser))
    assert [d.label for d in ser] == [d.label for d in registry.all_results()]
    labels = {d.label for d in par}
    for need in ("rayleigh-dimensional", "rayleigh-dimensionless", "gamma-definition", "wave-force",
                 "propulsion-force", "gamma0", "free-speed", "energy-balance", "circular-orbit",
                 "linearized-x", "linearized-y", "floquet-matrix", "characteristic-polynomial"):
        assert need in labels
