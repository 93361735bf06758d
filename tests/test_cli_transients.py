import json
import subprocess
import sys

import numpy as np
import pytest

from rayleigh_walker.derivations.cli import main
from rayleigh_walker.theory.steps import roots
from rayleigh_walker.theory.machinery import symbols as S
from rayleigh_walker.theory.models import get as get_model

PM = get_model("rayleigh")           # the paper's model through the generic pipeline


def run(*args):
    return subprocess.run([sys.executable, "-m", "rayleigh_walker.derivations.cli", *args],
                          capture_output=True, text=True, timeout=600)


def test_transient_json_and_csv(tmp_path, capsys):
    csv = tmp_path / "tr.csv"
    assert main(["transient", "--gamma", "2", "--initial", "1.5", "0", "0", "0.8", "--t-max", "60", "--json",
                 "--samples", "301", "--csv", str(csv)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["rtol"] == 1e-10 and data["method"] == "DOP853"
    assert len(data["samples"]["t"]) == 301
    assert abs(data["final"]["r"] - 1) < 1e-4 and abs(data["final"]["v"] - 1) < 1e-4
    lines = csv.read_text().splitlines()
    assert lines[0] == "t,x,y,vx,vy,r,v,E" and len(lines) == 302


def test_tones_json_contains_derived_families(capsys):
    assert main(["tones", "--gamma", "25.5", "--order", "3", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["tones"]
    assert all(set(r) == {"frequency", "decay", "order", "origin"} for r in rows)
    w = roots.x_frequencies(PM)(25.5)["slow+"] - 1
    by_origin = {r["origin"]: r for r in rows}
    assert by_origin["2*lambda_+"]["frequency"] == pytest.approx(1 + 2 * w, rel=1e-12)
    assert by_origin["3*lambda_+"]["order"] == 3
    assert all(r["frequency"] >= 0 for r in rows)


def test_spectrum_identifies_linear_tones_in_a_small_transient(capsys):
    assert main(["spectrum", "--gamma", "5", "--initial", "1.05", "0", "0", "1", "--t-max", "120", "--json"]) == 0
    tones = json.loads(capsys.readouterr().out)["tones"]
    assert all({"frequency", "decay", "amplitude", "phase", "identified_as"} <= set(t) for t in tones)
    ids = {t["identified_as"] for t in tones}
    assert {"lambda_+", "lambda_-"} <= ids
    fplus = [t for t in tones if t["identified_as"] == "lambda_+"][0]
    assert fplus["frequency"] == pytest.approx(roots.x_frequencies(PM)(5.0)["slow+"], rel=1e-6)


@pytest.mark.parametrize("args, word", [
    (["transient", "--gamma", "2", "--initial", "1", "0", "nan", "1", "--t-max", "5"], "initial"),
    (["transient", "--gamma", "2", "--initial", "1", "0", "0", "--t-max", "5"], "initial"),
    (["transient", "--gamma", "2", "--initial", "1", "0", "0", "1", "--t-max", "-5"], "t-max"),
    (["transient", "--gamma", "2", "--initial", "1", "0", "0", "1", "--t-max", "5", "--samples", "1.5"], "samples"),
    (["spectrum", "--gamma", "-2", "--initial", "1", "0", "0", "1", "--t-max", "50"], "gamma"),
    (["spectrum", "--gamma", "2", "--initial", "1", "0", "0", "1", "--t-max", "1"], "t-max"),
    (["tones", "--gamma", "2", "--order", "0"], "order"),
    (["tones", "--gamma", "x1", "--order", "2"], "gamma"),
])
def test_bad_transient_input_is_one_line_exit_2(args, word):
    res = run(*args)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    lines = [l for l in res.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and word in lines[0]


def test_csv_into_missing_folder_leaves_nothing(tmp_path):
    res = run("transient", "--gamma", "2", "--initial", "1", "0", "0", "1", "--t-max", "5",
              "--csv", str(tmp_path / "no" / "x.csv"))
    assert res.returncode == 2 and not (tmp_path / "no").exists()


@pytest.mark.parametrize("args, word", [
    (["floquet", "--gamma", "1e5"], "gamma"),                                   # monodromy range
    (["transient", "--gamma", "1e300", "--initial", "1", "0", "0", "1", "--t-max", "1"], "gamma"),
    (["transient", "--gamma", "1", "--initial", "1", "0", "0", "1e200", "--t-max", "1"], "initial"),
    (["transient", "--gamma", "1", "--initial", "1", "0", "0", "1", "--t-max", "1", "--rtol", "1"], "rtol"),
    (["transient", "--gamma", "1", "--initial", "1", "0", "0", "1", "--t-max", "1", "--rtol", "1e-30"], "rtol"),
    (["transient", "--gamma", "1", "--initial", "1", "0", "0", "1", "--t-max", "1", "--samples", "1"], "samples"),
    (["transient", "--gamma", "10", "--initial", "1", "0", "0", "1", "--t-max", "1e300"], "t-max"),
    (["spectrum", "--gamma", "1", "--initial", "1.1", "0", "0", "1", "--t-max", "1e6"], "t-max"),
    (["spectrum", "--gamma", "1", "--initial", "1.1", "0", "0", "1", "--t-max", "40", "--order", "30"], "order"),
    (["tones", "--gamma", "1", "--order", "12"], "order"),
    (["reproduce", "--out", ""], "--out"),
])
def test_out_of_range_input_is_refused_before_any_work(args, word, capsys):
    assert main(args) == 2
    err = [l for l in capsys.readouterr().err.splitlines() if l.strip()]
    assert len(err) == 1 and word in err[0] and "allowed" in err[0]


def test_csv_to_a_folder_is_refused(tmp_path, capsys):
    assert main(["transient", "--gamma", "2", "--initial", "1", "0", "0", "1", "--t-max", "5",
                 "--csv", str(tmp_path) + "/"]) == 2
    assert "folder" in capsys.readouterr().err and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("g", [1e-12, 1e10, 1e30])
def test_exact_exponents_and_tones_keep_their_digits_at_extreme_gamma(g):
    """The Cardano forms cancel ~2 |log10 Gamma| digits; mpmath precision is sized to Gamma, so the
    slow pair decays at 1/(2 Gamma) (large) or Gamma/2 (small), the leading terms of the series."""
    from rayleigh_walker.numerics.studies import identify
    from rayleigh_walker.numerics.studies.floquet import exact
    asy = roots.asymptotics(PM)["large" if g > 1 else "small"]["slow+"]
    import sympy as sp
    lead = float(sp.re(sp.N(asy.subs(S.Gamma, sp.Float(g, 60)), 40)))
    ex = exact(g)
    assert ex["slow+"].real == pytest.approx(lead, rel=1e-6)
    fam = {r["origin"]: r for r in identify.predicted_tones(g, 2)}
    assert fam["2*lambda_+"]["decay"] == pytest.approx(-2 * lead, rel=1e-6)


def test_orbit_tone_is_identified_by_its_decay_not_only_its_frequency(capsys):
    assert main(["spectrum", "--gamma", "1", "--initial", "1.1", "0", "0", "1", "--t-max", "40", "--json"]) == 0
    tones = json.loads(capsys.readouterr().out)["tones"]
    carrier = max(tones, key=lambda t: t["amplitude"])
    assert carrier["identified_as"] == "orbit"
    # measured by the pencil, independently of the tone rule: the circle itself, f = 1 and no decay
    assert carrier["frequency"] == pytest.approx(1.0, abs=1e-6) and abs(carrier["decay"]) < 1e-6
