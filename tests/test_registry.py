from rayleigh_walker.theory import registry


def test_parallel_and_serial_derivations_agree():
    par = registry.all_results(parallel=True)
    ser = registry.all_results(parallel=False)
    assert [d.label for d in par] == [d.label for d in ser]
    assert all(p.equation == s.equation and p.paper == s.paper for p, s in zip(par, ser))
    assert all(len(p.steps) == len(s.steps) for p, s in zip(par, ser))
    labels = {d.label for d in par}
    for need in ("rayleigh-dimensional", "rayleigh-dimensionless", "gamma-definition", "wave-force",
                 "propulsion-force", "gamma0", "free-speed", "energy-balance", "circular-orbit",
                 "linearized-x", "linearized-y", "floquet-matrix", "characteristic-polynomial"):
        assert need in labels
