"""The `orbit` command: JSON in SI units ({"free_speed", "orbits": [...]}), the one-bounce and Rayleigh models
(the path-memory model: tests/test_pathmemory.py), and one-line errors with exit status 2."""
import json
import math
import subprocess
import sys

import pytest

from rayleigh_walker.derivations.cli import main
from rayleigh_walker.theory.paper import printed as paper

KEYS = {"radius", "orbital_frequency", "speed", "stable", "rightmost_root"}
# a walker of round numbers (not the paper's calibration): gamma_0 = Ch_0 k_F^2 T_F/2 - mu_0 > 0
WALKER = ["--mass", "1e-7", "--drag", "2e-6", "--wave-coupling", "1e-10", "--k-faraday", "1300",
          "--t-faraday", "0.025", "--kappa", "4e-8"]


def run(*args):
    return subprocess.run([sys.executable, "-m", "rayleigh_walker.derivations.cli", *args],
                          capture_output=True, text=True, timeout=600)


def orbit_json(capsys, *args):
    """The one orbit of a one-bounce or Rayleigh run (its free speed is checked in the first test)."""
    assert main(["orbit", *args, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"free_speed", "orbits"} and len(out["orbits"]) == 1
    return out["orbits"][0]


def test_orbit_json_has_the_si_keys_for_both_models(capsys):
    for model in ("rayleigh", "one-bounce"):
        out = orbit_json(capsys, "--model", model, *WALKER)
        assert set(out) == KEYS and set(out["rightmost_root"]) == {"re", "im"}
        assert isinstance(out["stable"], bool)
        assert out["stable"] == (out["rightmost_root"]["re"] < 0)
    # independent references for the speed: the tangential force balance of each model, evaluated with
    # scipy's Bessel function (one-bounce) and the appendix's cubic free speed by hand (Rayleigh)
    from scipy.special import j1
    m, mu0, ch0, kF, TF, kappa = (float(v) for v in WALKER[1::2])
    one = orbit_json(capsys, "--model", "one-bounce", *WALKER)
    R, W, V = one["radius"], one["orbital_frequency"], one["speed"]
    assert mu0 * V == pytest.approx(ch0 * kF * j1(2 * kF * R * math.sin(W * TF / 2)) * math.cos(W * TF / 2),
                                    rel=1e-9)
    assert kappa == pytest.approx(m * W**2 + mu0 * W * math.tan(W * TF / 2), rel=1e-9)
    ray = orbit_json(capsys, "--model", "rayleigh", *WALKER)
    gamma0 = ch0 * kF**2 * TF / 2 - mu0
    assert ray["speed"] == pytest.approx(math.sqrt(16 * gamma0 / (ch0 * kF**4 * TF**3)), rel=1e-12)


def test_rayleigh_orbit_turns_at_the_well_frequency_and_one_bounce_slower(capsys):
    omega = math.sqrt(4e-8 / 1e-7)
    ray = orbit_json(capsys, "--model", "rayleigh", *WALKER)
    one = orbit_json(capsys, "--model", "one-bounce", *WALKER)
    assert ray["orbital_frequency"] == pytest.approx(omega, rel=1e-12)
    # the radial wave force points outward: it lowers the frequency and widens the orbit
    assert one["orbital_frequency"] < omega
    assert one["radius"] > ray["radius"]
    assert one["stable"] and ray["stable"]


def test_orbit_frequency_relation_holds_for_the_one_bounce_output(capsys):
    out = orbit_json(capsys, "--model", "one-bounce", *WALKER)
    W = out["orbital_frequency"]
    # kappa = m Omega^2 + mu_0 Omega tan(Omega T_F/2), written out here from the radial and tangential balances
    assert 1e-7 * W**2 + 2e-6 * W * math.tan(W * 0.025 / 2) == pytest.approx(4e-8, rel=1e-10)


def test_orbit_defaults_are_the_papers_drop(capsys):
    out = orbit_json(capsys, "--model", "rayleigh")
    # the paper's Gamma and T_V: omega = 1/(Gamma T_V); V_0 within the cubic truncation of the drop's speed
    G, T_V = paper.GAMMA_EXPERIMENT.value, paper.T_V.si
    assert out["orbital_frequency"] == pytest.approx(1 / (G * T_V), rel=1e-12)
    assert out["speed"] == pytest.approx(paper.DROP_SPEED.si, rel=5e-3)


def test_free_speed_is_the_exact_one_for_one_bounce_and_v0_for_rayleigh(capsys):
    m, mu0, ch0, kF, TF, kappa = (float(v) for v in WALKER[1::2])
    for model in ("one-bounce", "rayleigh"):
        assert main(["orbit", "--model", model, *WALKER, "--json"]) == 0
        out = json.loads(capsys.readouterr().out)
        if model == "one-bounce":      # the untruncated balance mu_0 V = C h_0 k_F J_1(k_F V T_F), by scipy
            from scipy.optimize import brentq
            from scipy.special import j1
            V = brentq(lambda v: mu0 * v - ch0 * kF * j1(kF * v * TF), 1e-9, 3.8317 / (kF * TF))
            assert out["free_speed"] == pytest.approx(V, rel=1e-9)
        else:
            assert out["free_speed"] == pytest.approx(out["orbits"][0]["speed"], rel=1e-12)


@pytest.mark.parametrize("args, words", [
    (["--memory", "10"], ["memory", "path-memory"]),
    (["--wave-amplitude", "1e-6"], ["wave-amplitude", "path-memory"]),
    (["--drag", "-1"], ["drag", "-1"]),
    (["--drag", "nan"], ["drag", "nan"]),
    (["--mass", "0"], ["mass", "0"]),
    (["--kappa", "inf"], ["kappa", "inf"]),
    (["--t-faraday", "abc"], ["t-faraday", "abc"]),
    (["--drag", "1"], ["no walking state", "mu_0"]),
    (["--kappa", "1000"], ["kappa", "no walking orbit"]),
])
def test_bad_orbit_parameters_get_one_line_and_exit_2(args, words):
    r = run("orbit", "--model", "one-bounce", *args)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    for w in words:
        assert w in lines[0]


def test_unknown_model_and_missing_model_exit_2():
    for args in (["--model", "bogus"], []):
        r = run("orbit", *args)
        assert r.returncode == 2 and "Traceback" not in r.stderr
        assert "--model" in r.stderr


def test_orbit_help_states_units_and_defaults():
    r = run("orbit", "--help")
    assert r.returncode == 0
    for w in ("rad/s", "[m]", "kg/s", f"{paper.DROP_DIAMETER.text} um", f"{paper.T_V.text} s",
              paper.GAMMA_EXPERIMENT.text, "C h_0"):
        assert w in r.stdout
