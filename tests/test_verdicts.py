"""The verdict policy (derivations/ledger/verdicts.py) and every claim's verdict, pinned.

A change of the code that changes a verdict fails `test_claim_verdict[<id>]`, which says which verdict
moved; update EXPECTED only with the reason in the commit message and the issue note.

The pinned verdicts are a snapshot: EXPECTED was written from the ledger's own output, so these tests guard the
verdicts against change, not against error. That a verdict is right rests on the tests of the computations behind
each claim; the policy tests at the top of this file (verdict, numeric, against) check the policy itself.
"""
import json
import math

import pytest

from rayleigh_walker.derivations import ledger
from rayleigh_walker.derivations.ledger import claims, verdicts
from rayleigh_walker.derivations.ledger.verdicts import CHECK_FAILED, NOT_REPRODUCED, PARTLY, REPRODUCED, Check, Part, Tolerance, against, exact, numeric, verdict
from rayleigh_walker.theory.paper import printed as paper

#: the verdict of every claim of the ledger
EXPECTED = {
    "appendix-gamma0": PARTLY,
    "appendix-free-speed": PARTLY,
    "energy-balance": REPRODUCED,
    "circular-orbit-radius": REPRODUCED,
    "gamma-m-conversion": REPRODUCED,
    "linearized-equations": REPRODUCED,
    "floquet-matrix": REPRODUCED,
    "floquet-fs": REPRODUCED,
    "floquet-f0": REPRODUCED,
    "floquet-f1": REPRODUCED,
    "floquet-stability": PARTLY,
    "gamma-m-linear": NOT_REPRODUCED,
    "gamma-m-transient": NOT_REPRODUCED,
    "transient-regimes": PARTLY,
    "fn-plus-2": NOT_REPRODUCED,
    "fn-plus-3": NOT_REPRODUCED,
    "orbit-prefactor": NOT_REPRODUCED,
    "rayleigh-reduction-one-bounce": PARTLY,
    "friction-laws": PARTLY,
    "rayleigh-from-path-memory": REPRODUCED,
    "orbit-prefactor-path-memory": PARTLY,
    "low-memory-regime": NOT_REPRODUCED,
    "short-memory-linear-stability": REPRODUCED,
}

TOL = Tolerance.named(0.1, "test tolerance")
PASS = Check("passes", 0.0, 1e-6)
FAIL = Check("fails", 1.0, 1e-6)


# --- the policy itself --------------------------------------------------------------------------

def test_numeric_part_holds_up_to_the_tolerance_and_not_beyond():
    assert numeric("x", 1.0, 1.0 + 0.0999, TOL).holds
    assert numeric("x", 1.0, 1.0 - 0.0999, TOL).holds
    assert not numeric("x", 1.0, 1.0 + 0.1001, TOL).holds
    assert not numeric("x", 1.0, 1.0 - 0.1001, TOL).holds
    assert not numeric("x", float("nan"), 1.0, TOL).holds
    assert not numeric("x", float("inf"), 1.0, TOL).holds


def test_verdict_from_parts_all_none_some():
    yes, no = exact("a", True), exact("b", False)
    assert verdict([yes]) == REPRODUCED
    assert verdict([yes, yes]) == REPRODUCED
    assert verdict([no]) == NOT_REPRODUCED
    assert verdict([no, no]) == NOT_REPRODUCED
    assert verdict([yes, no]) == PARTLY
    with pytest.raises(ValueError):
        verdict([])


@pytest.mark.parametrize("parts", [[exact("a", True)], [exact("a", False)], [exact("a", True), exact("b", False)]])
def test_a_failed_check_overrides_every_comparison(parts):
    assert verdict(parts, [PASS]) != CHECK_FAILED
    assert verdict(parts, [PASS, FAIL]) == CHECK_FAILED
    assert verdict(parts, [Check("nan", float("nan"), 1.0)]) == CHECK_FAILED


def test_exit_status_is_one_only_for_a_failed_check():
    assert verdicts.exit_status([REPRODUCED, NOT_REPRODUCED, PARTLY]) == 0
    assert verdicts.exit_status([REPRODUCED, CHECK_FAILED]) == 1


def test_tolerance_needs_a_reason():
    with pytest.raises(ValueError):
        Tolerance.named(0.1, "")
    with pytest.raises(ValueError):
        Tolerance.named(-1.0, "negative")


@pytest.mark.parametrize("text, half", [("1.75", 0.005), ("25.5", 0.05), ("7", 0.5), ("0.025", 0.0005),
                                        ("4.75", 0.005), ("5", 0.5)])
def test_half_unit_in_the_last_printed_digit(text, half):
    assert paper.Printed(text, "q", "here").half_unit == pytest.approx(half)


def test_stated_uncertainty_wins_over_printed_digits():
    assert paper.PREFACTOR_A.tolerance == 0.05 and paper.PREFACTOR_A.half_unit == pytest.approx(0.05)
    assert paper.F3_PLUS.tolerance == 0.02 and paper.F3_PLUS.half_unit == 0.5
    assert paper.GAMMA_M.tolerance == pytest.approx(0.005)
    assert Tolerance.printed(paper.LAMBDA_F).value == pytest.approx(0.005e-3)      # SI
    part = against("a", 1.24, paper.PREFACTOR_A)
    assert part.holds and not against("a", 1.26, paper.PREFACTOR_A).holds


def test_printed_values_are_defined_once():
    values = paper.all_printed()
    assert len(values) >= 25
    for name, p in values.items():
        assert p.where and p.quantity, name
        float(p.text)


# --- every claim, pinned ------------------------------------------------------------------------

def test_every_claim_is_pinned():
    assert set(ledger.load()) == set(EXPECTED)


@pytest.fixture(scope="module")
def by_id(report_json):
    return {c["id"]: c for c in report_json["claims"]}


@pytest.mark.slow
@pytest.mark.parametrize("cid", sorted(EXPECTED))
def test_claim_verdict(by_id, cid):
    got = by_id[cid]["verdict"]
    assert got == EXPECTED[cid], f"verdict of {cid} changed from {EXPECTED[cid]!r} to {got!r}: {by_id[cid]['detail']}"


def _rejudge(c, parts=None, checks=None):
    parts = [Part.from_json(p) for p in c["parts"]] if parts is None else parts
    checks = [Check.from_json(k) for k in c["checks"]] if checks is None else checks
    return verdict(parts, checks)


@pytest.mark.slow
@pytest.mark.parametrize("cid", sorted(EXPECTED))
def test_claim_verdict_follows_the_policy_across_its_tolerances(by_id, cid):
    """The stored parts give the stored verdict; each numerical part flips when its paper value moves just
    across its tolerance, and a failing check turns the claim into 'check failed'."""
    c = by_id[cid]
    assert _rejudge(c) == c["verdict"]
    parts = [Part.from_json(p) for p in c["parts"]]
    for i, p in enumerate(parts):
        if not p.numerical:
            continue
        tol = p.tolerance.value
        for inside in (True, False):
            moved = p.toolkit + (0.999 if inside else 1.001) * tol * (1 if p.paper >= p.toolkit else -1)
            q = p.with_paper(moved)
            assert q.holds is inside, (cid, p.name, moved)
            others = parts[:i] + [q] + parts[i + 1:]
            held = sum(x.holds for x in others)
            want = REPRODUCED if held == len(others) else (NOT_REPRODUCED if held == 0 else PARTLY)
            assert _rejudge(c, parts=others) == want
    checks = [Check.from_json(k) for k in c["checks"]]
    assert checks, f"{cid} has no independent check"
    assert _rejudge(c, checks=[checks[0].failed()] + checks[1:]) == CHECK_FAILED


@pytest.mark.slow
def test_partly_reproduced_claims_list_their_parts(by_id):
    for c in by_id.values():
        if c["verdict"] == PARTLY:
            assert "holds:" in c["detail"] and "fails:" in c["detail"], c["id"]
            assert len(c["parts"]) > 1


def test_forced_check_failure_gives_check_failed_and_exit_1(tmp_path, monkeypatch, capsys):
    """A real claim whose independent check fails: the report is written, the verdict is 'check failed' and
    `reproduce` exits 1."""
    from rayleigh_walker.derivations import cli
    from rayleigh_walker.derivations.ledger import foundation as ledger_foundation
    from rayleigh_walker.derivations.report import write as report
    everything = ledger.load()
    monkeypatch.setattr(ledger, "load", lambda: {"gamma-m-conversion": everything["gamma-m-conversion"]})
    monkeypatch.setattr(ledger, "load_beyond", lambda: {})
    monkeypatch.setattr(ledger_foundation, "reduction_error", lambda: math.inf)
    monkeypatch.setattr(report, "FIGURES", {})
    monkeypatch.setattr(report, "MEMORY_JOBS", [])
    monkeypatch.setattr(report, "all_equations", lambda: [])
    # the results cache is keyed by the sources, which a monkeypatch does not change: off, so computed here, never stored
    monkeypatch.setattr(report.codegen, "enabled", lambda: False)
    out = tmp_path / "rep"
    assert cli.main(["reproduce", "--out", str(out), "--quiet", "--no-pdf"]) == 1
    assert "gamma-m-conversion" in capsys.readouterr().err
    rep = json.loads((out / "report.json").read_text())
    (c,) = rep["claims"]
    assert c["verdict"] == CHECK_FAILED
    assert (out / "findings.md").exists() and (out / "report.md").exists()
