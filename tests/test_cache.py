"""The cache of generated code (theory.machinery.codegen): warm starts without SymPy, entries that cannot be trusted
rebuilt, the opt-outs honoured."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rayleigh_walker.theory.machinery import codegen

ROOT = Path(__file__).resolve().parents[1]

#: the numeric commands that must not import SymPy once the cache is warm (the issue's list)
WARM = {
    "floquet exact": ["floquet", "--gamma", "25.5", "--method", "exact", "--json"],
    "floquet monodromy": ["floquet", "--gamma", "25.5", "--method", "monodromy", "--json"],
    "tones": ["tones", "--gamma", "25.5", "--order", "3", "--json"],
    "transient": ["transient", "--gamma", "2", "--initial", "1.3", "0", "0", "1.3", "--t-max", "20", "--json"],
    "spectrum": ["spectrum", "--gamma", "2", "--initial", "1.3", "0", "0", "1.3", "--t-max", "60", "--json"],
    "orbit one-bounce": ["orbit", "--model", "one-bounce", "--json"],
    "orbit rayleigh": ["orbit", "--model", "rayleigh", "--json"],
    "orbit path-memory": ["orbit", "--model", "path-memory", "--max-radius", "0.005", "--json"],
    "analyze built-in": ["analyze", "--model", "rotating-bath", "--json"],
    "analyze file": ["analyze", "--model-file", str(ROOT / "examples" / "my_model.py"), "--json"],
}

PROBE = """
import json, sys
from rayleigh_walker.derivations.cli import main
rc = main(sys.argv[1:])
print(json.dumps({"rc": rc, "sympy": "sympy" in sys.modules}), file=sys.stderr)
"""


def _run(argv, cache_home, **env):
    e = {k: v for k, v in os.environ.items() if k != "RAYLEIGH_WALKER_NO_CACHE"}
    e.update(XDG_CACHE_HOME=str(cache_home), **env)
    res = subprocess.run([sys.executable, "-c", PROBE, *argv], capture_output=True, text=True, env=e, timeout=600)
    probe = json.loads(res.stderr.strip().splitlines()[-1])
    assert probe["rc"] == 0, res.stderr
    return probe, res.stdout


@pytest.mark.slow
def test_warm_cache_numeric_commands_do_not_import_sympy(tmp_path):
    """Cold: each command derives (SymPy) and fills the cache; warm: the same command, the same stdout,
    and SymPy never imported."""
    for name, argv in WARM.items():
        home = tmp_path / name.replace(" ", "-")          # each command from an empty cache
        cold, out_cold = _run(argv, home)
        warm, out_warm = _run(argv, home)
        assert cold["sympy"], f"{name}: the cold run should have derived"
        assert not warm["sympy"], f"{name}: imported SymPy with a warm cache"
        assert out_warm == out_cold, name


def test_no_cache_flag_and_variable_write_nothing_and_derive(tmp_path):
    argv = ["floquet", "--gamma", "25.5", "--method", "exact", "--json"]
    p1, out1 = _run(argv + ["--no-cache"], tmp_path)
    assert p1["sympy"] and not (tmp_path / "rayleigh-walker").exists()
    p2, out2 = _run(argv, tmp_path, RAYLEIGH_WALKER_NO_CACHE="1")
    assert p2["sympy"] and not (tmp_path / "rayleigh-walker").exists()
    assert out1 == out2


# --- in-process: a recipe whose entries are tampered with is rebuilt --------------------------------

@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("RAYLEIGH_WALKER_NO_CACHE", raising=False)
    monkeypatch.setattr(codegen, "_ENABLED", [True])
    codegen.clear_memory()
    yield tmp_path / "rayleigh-walker" / codegen.toolkit_version()
    codegen.clear_memory()


def _recipe(calls):
    import sympy as sp
    x = sp.Symbol("x")

    def build():
        calls.append(1)
        return {"functions": [((x,), sp.besselj(0, x) * sp.exp(-x) + x**3, ["scipy", "numpy"], False)],
                "payload": {"label": "test"}}
    return build


def _generate(calls):
    codegen.clear_memory()                  # a new process, as far as the cache is concerned
    return codegen.generate("test/recipe", _recipe(calls))


def _entries(folder):
    index = next((folder / "index").glob("*.json"))
    (key,) = json.loads(index.read_text())["keys"]
    return index, folder / f"{key}.json"


def test_a_warm_entry_is_used_without_building(cache):
    calls = []
    first = _generate(calls)
    again = _generate(calls)
    assert calls == [1]                      # built once, then loaded
    assert again["payload"] == {"label": "test"}
    assert again["functions"][0](0.7) == first["functions"][0](0.7)


def test_an_entry_of_another_version_is_rebuilt(cache):
    calls = []
    ref = _generate(calls)["functions"][0](0.7)
    index, entry = _entries(cache)
    for path in (index, entry):
        data = json.loads(path.read_text())
        data.pop("digest")
        data["version"] = "0.1.0+0123456789abcdef"             # what an older toolkit wrote
        codegen._write_atomic(path, data)                       # with a valid digest: only the version is wrong
        got = _generate(calls)
        assert len(calls) == 2 + (path == entry), "an entry of another version was trusted"
        assert got["functions"][0](0.7) == ref
        assert json.loads(path.read_text())["version"] == codegen.toolkit_version()     # rewritten


@pytest.mark.parametrize("damage", ["truncate", "garbage", "flip-a-digit", "empty"])
def test_a_corrupt_entry_is_rebuilt(cache, damage):
    calls = []
    ref = _generate(calls)["functions"][0](0.7)
    _, entry = _entries(cache)
    text = entry.read_text()
    if damage == "truncate":
        text = text[: len(text) // 2]
    elif damage == "garbage":
        text = "\x00\xff not json"
    elif damage == "flip-a-digit":            # still JSON and still runs, but not what was written
        assert "** 3" in text or "**3" in text
        text = text.replace("**3", "**4").replace("** 3", "** 4")
    else:
        text = ""
    entry.write_text(text, errors="surrogateescape")
    got = _generate(calls)
    assert calls == [1, 1], f"a {damage} entry was trusted"
    assert got["functions"][0](0.7) == ref
    assert codegen._read(entry) is not None                     # and written again, whole


def test_concurrent_writers_leave_whole_entries(cache):
    """Several processes building the same recipe at once: every entry on disk is whole (atomic renames)."""
    code = ("import sys; from rayleigh_walker.theory import compiled; cm = compiled.builtin('rayleigh'); "
            "cm.exponents('numpy'); cm.inertial(1); cm.rhs('numpy')")
    env = {**os.environ, "XDG_CACHE_HOME": str(cache.parents[1])}
    env.pop("RAYLEIGH_WALKER_NO_CACHE", None)
    procs = [subprocess.Popen([sys.executable, "-c", code], env=env) for _ in range(4)]
    assert all(p.wait(timeout=600) == 0 for p in procs)
    files = list(cache.rglob("*.json"))
    assert files and all(codegen._read(f) is not None for f in files)
    assert not list(cache.rglob(".tmp-*"))


# --- cached results (the report's branch figures) -------------------------------------------------------------

def test_a_cached_result_is_reused_and_computed_anew_when_its_code_or_inputs_change(cache, tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    (src / "a.py").write_text("x = 1\n")
    calls = []

    def compute():
        calls.append(1)
        return {"value": 1.5 * len(calls)}
    first, hit = codegen.cached_result("test/result", {"n": 3}, compute, sources=(src,))
    assert (first, hit, len(calls)) == ({"value": 1.5}, False, 1)
    again, hit = codegen.cached_result("test/result", {"n": 3}, compute, sources=(src,))
    assert (again, hit, len(calls)) == ({"value": 1.5}, True, 1)
    codegen.cached_result("test/result", {"n": 4}, compute, sources=(src,))
    assert len(calls) == 2                                   # other inputs
    (src / "a.py").write_text("x = 2\n")
    _, hit = codegen.cached_result("test/result", {"n": 3}, compute, sources=(src,))
    assert not hit and len(calls) == 3                       # changed code
    # a damaged entry is computed again, never trusted
    for p in (cache / "results").glob("*.json"):
        p.write_text(p.read_text().replace("4.5", "9.5"))
    value, hit = codegen.cached_result("test/result", {"n": 3}, compute, sources=(src,))
    assert not hit and value == {"value": 6.0}


def test_a_cached_result_is_not_stored_with_the_cache_off(cache, tmp_path, monkeypatch):
    monkeypatch.setattr(codegen, "_ENABLED", [False])
    calls = []
    for _ in range(2):
        _, hit = codegen.cached_result("test/off", {}, lambda: calls.append(1) or 1.0, sources=())
        assert not hit
    assert len(calls) == 2 and not (cache / "results").exists()
