"""Run options of every command: --workers / --scheduler (sweeps), --quiet / --progress, --no-cache."""
import json
import subprocess
import sys

import pytest

from rayleigh_walker.derivations import ledger
from rayleigh_walker.derivations import cli
from rayleigh_walker.derivations.report import write as report

GAMMAS = ["0.5", "2", "7", "25.5"]


def run(*args):
    return subprocess.run([sys.executable, "-m", "rayleigh_walker.derivations.cli", *args],
                          capture_output=True, text=True, timeout=600)


def test_floquet_on_two_workers_equals_serial_and_stdout_stays_json():
    one = run("floquet", "--gamma", *GAMMAS, "--workers", "1", "--json")
    two = run("floquet", "--gamma", *GAMMAS, "--workers", "2", "--json", "--progress")
    assert one.returncode == two.returncode == 0, one.stderr + two.stderr
    assert json.loads(one.stdout) == json.loads(two.stdout)
    assert one.stderr == ""                                 # stderr is no terminal here: no bar
    assert "floquet" in two.stderr and "4/4" in two.stderr   # --progress shows it anyway, on stderr only
    quiet = run("floquet", "--gamma", *GAMMAS, "--json", "--progress", "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == "" and json.loads(quiet.stdout) == json.loads(one.stdout)


@pytest.mark.parametrize("args, word", [
    (["floquet", "--gamma", "2", "--workers", "0"], "workers"),
    (["floquet", "--gamma", "2", "--workers", "two"], "workers"),
    (["tones", "--gamma", "2", "--workers", "2"], "workers"),          # not a sweep: no such option
    (["floquet", "--gamma", "2", "3", "--scheduler", "nonsense::"], "scheduler"),
])
def test_bad_run_options_are_one_line_and_exit_2(args, word):
    res = run(*args)
    assert res.returncode == 2 and "Traceback" not in res.stderr and res.stdout == ""
    lines = [l for l in res.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and word in lines[0], res.stderr


def test_every_command_documents_the_run_options():
    for command in cli.COMMANDS:
        text = run(command, "--help").stdout
        for opt in ("--no-cache", "--quiet", "--progress"):
            assert opt in text, (command, opt)
        assert ("--workers" in text and "--scheduler" in text) == (command in cli.SWEEPS), command


def test_reproduce_shows_its_stages_with_progress(tmp_path, monkeypatch, capsys):
    everything = ledger.load()
    monkeypatch.setattr(ledger, "load", lambda: {"gamma-m-conversion": everything["gamma-m-conversion"]})
    monkeypatch.setattr(ledger, "load_beyond", lambda: {})
    monkeypatch.setattr(report, "FIGURES", {})
    monkeypatch.setattr(report, "MEMORY_JOBS", [])
    monkeypatch.setattr(report, "all_equations", lambda: [])
    # the results cache is keyed by the sources, which a monkeypatch does not change: off, so computed here, never stored
    monkeypatch.setattr(report.codegen, "enabled", lambda: False)
    assert cli.main(["reproduce", "--out", str(tmp_path / "rep"), "--no-pdf", "--progress"]) == 0
    cap = capsys.readouterr()
    assert "reproduce" in cap.err and "claim gamma-m-conversion" in cap.err and "%" in cap.err
    assert cap.out.startswith("1 claims:")
    assert cli.main(["reproduce", "--out", str(tmp_path / "rep2"), "--no-pdf", "--quiet"]) == 0
    assert capsys.readouterr().err == ""
