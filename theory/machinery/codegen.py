"""Generated code, cached on disk, so that a warm start needs no SymPy.

Every callable the toolkit generates from a derived expression (`sympy.lambdify`, numpy, scipy, math or
mpmath back end) can go through `generate`. The first call builds it with SymPy and writes it to the
cache; later processes load the generated source without importing SymPy.

Where: `$XDG_CACHE_HOME/rayleigh-walker`, or `~/.cache/rayleigh-walker` where that variable is unset.
Off: `RAYLEIGH_WALKER_NO_CACHE=1`, or `set_enabled(False)` (the CLI's --no-cache).

Keys. An entry is content-addressed: its key is a SHA-256 of the toolkit version, the back end and the
`srepr` of the arguments and of the expressions, so a changed derivation cannot reuse a stale entry.
The warm path cannot compute an expression without SymPy, so each recipe (a name such as
"rayleigh/exponents/mpmath") also has an index entry, keyed by its name and the toolkit version, that
points to the content. The toolkit version is the package version plus a fingerprint of the source of
`theory/` (where every expression is derived) and of the versions of sympy, numpy, scipy and mpmath:
any edit of a derivation, or another library, changes it.

Safety. An entry is JSON: the version, the key, the generated source, where each global name of the
source comes from (a public module: numpy, scipy.special, math, cmath, mpmath, builtins; or a number),
and a SHA-256 digest of all that. An entry that does not parse, fails its digest, has another version
or key, or fails to load is rebuilt, never trusted.
Entries are written to a temporary file in the same folder and renamed (atomic), so concurrent writers
never leave a half-written entry. A generated function that needs anything else (a SymPy object) is
not cached: it is built each time.
"""
from __future__ import annotations

import hashlib
import importlib
import json
import os
import tempfile
from pathlib import Path
from typing import Callable

PUBLIC = ("numpy", "scipy.special", "math", "cmath", "mpmath", "builtins")
#: tried after PUBLIC, where installed: the functions of code generated for JAX (the mode integrator's backend)
OPTIONAL = ("jax.numpy",)
_ENABLED = [os.environ.get("RAYLEIGH_WALKER_NO_CACHE", "") not in ("1", "true", "yes")]
_MEMORY: dict = {}
_VERSION: list = []


def set_enabled(flag: bool) -> None:
    _ENABLED[0] = bool(flag) and os.environ.get("RAYLEIGH_WALKER_NO_CACHE", "") not in ("1", "true", "yes")


def enabled() -> bool:
    return _ENABLED[0]


def cache_root() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rayleigh-walker"


def toolkit_version() -> str:
    """The package version plus a fingerprint of the theory/ sources and of the versions of the libraries
    the generated code is made by and calls (cheap: reads and hashes ~40 files, no import)."""
    if not _VERSION:
        from importlib.metadata import PackageNotFoundError, version
        try:
            v = version("rayleigh-walker")
        except PackageNotFoundError:
            v = "0"
        h = hashlib.sha256()
        for lib in ("sympy", "numpy", "scipy", "mpmath"):
            try:
                h.update(f"{lib}={version(lib)};".encode())
            except PackageNotFoundError:
                h.update(f"{lib}=?;".encode())
        here = Path(__file__).resolve().parent.parent      # theory/, every folder of it
        for p in sorted(here.rglob("*.py")):
            h.update(p.relative_to(here).as_posix().encode())
            h.update(p.read_bytes())
        _VERSION.append(f"{v}+{h.hexdigest()[:16]}")
    return _VERSION[0]


def _folder() -> Path:
    return cache_root() / toolkit_version()


def _write_atomic(path: Path, data: dict) -> None:
    data = {**data, "digest": _digest(data)}
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(data, fh)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def _digest(data: dict) -> str:
    """SHA-256 of an entry without its digest: a flipped byte anywhere in it is seen on reading."""
    body = {k: v for k, v in data.items() if k != "digest"}
    return hashlib.sha256(json.dumps(body, sort_keys=True).encode()).hexdigest()


def _read(path: Path):
    """The entry at path, or None where it is missing, unreadable, not JSON or fails its digest."""
    try:
        with open(path) as fh:
            data = json.load(fh)
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("digest") != _digest(data):
        return None
    return data


# --- turning a lambdified function into portable source, and back ----------------------------------

def _origin(name: str, obj) -> list:
    """Where the global `name` of generated code comes from: ['module', m], ['attr', m, a] or ['value', repr]."""
    import types
    if isinstance(obj, types.ModuleType):
        return ["module", obj.__name__]
    if isinstance(obj, (int, float, complex)) and not isinstance(obj, bool):
        return ["value", repr(obj)]
    for mod in PUBLIC + OPTIONAL:
        if mod in OPTIONAL and not str(getattr(obj, "__module__", "") or "").startswith(mod.partition(".")[0]):
            continue                                   # never import an optional module for another's function
        m = importlib.import_module(mod)
        if getattr(m, name, None) is obj:
            return ["attr", mod, name]
        qual = getattr(obj, "__name__", None)
        if qual and getattr(m, qual, None) is obj:
            return ["attr", mod, qual]
    raise TypeError(f"generated code uses {name} = {obj!r}, which is not from a public numeric module")


def _portable(fn) -> dict:
    """{'source', 'names'} of a function made by sympy.lambdify."""
    import inspect
    src = inspect.getsource(fn)
    names = {}
    code = fn.__code__
    used = set(code.co_names)
    for const in code.co_consts:                         # nested code objects (cse helpers)
        if hasattr(const, "co_names"):
            used |= set(const.co_names)
    for n in sorted(used):
        if n in fn.__globals__:
            names[n] = _origin(n, fn.__globals__[n])
    return {"source": src, "function": fn.__name__, "names": names}


def _number(text: str):
    for kind in (int, float, complex):
        try:
            return kind(text)
        except ValueError:
            continue
    raise ValueError(f"not a number: {text!r}")


def _load(part: dict):
    ns = {}
    for n, how in part["names"].items():
        if how[0] == "module":
            ns[n] = importlib.import_module(how[1])
        elif how[0] == "attr":
            ns[n] = getattr(importlib.import_module(how[1]), how[2])
        elif how[0] == "value":
            ns[n] = _number(how[1])
        else:
            raise ValueError(f"unknown origin {how}")
    exec(compile(part["source"], f"<rayleigh-walker cached {part['function']}>", "exec"), ns)
    return ns[part["function"]]


# --- the public entry ------------------------------------------------------------------------------

def lambdify_key(args, exprs, modules, cse: bool) -> str:
    """The content key: SHA-256 of the toolkit version, back end, srepr of the arguments and expressions."""
    import sympy as sp
    h = hashlib.sha256()
    for part in (toolkit_version(), repr(modules), repr(cse), sp.srepr(tuple(args)), sp.srepr(exprs)):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()


def generate(name: str, build: Callable, payload_only: bool = False):
    """The recipe `name`: from memory, from the cache, or built now (and cached).

    build() returns a dict with any of: 'functions': [(args, exprs, modules, cse)] to lambdify, and
    'payload': JSON-able data. Returns {'functions': [callables], 'payload': ...}. Nothing of SymPy is
    imported unless the recipe has to be built."""
    if name in _MEMORY:
        return _MEMORY[name]
    out = _from_cache(name) if enabled() else None
    if out is None:
        out = _build_and_store(name, build)
    _MEMORY[name] = out
    return out


def _index_path(name: str) -> Path:
    return _folder() / "index" / (hashlib.sha256(name.encode()).hexdigest() + ".json")


def _from_cache(name: str):
    idx = _read(_index_path(name))
    if not idx or idx.get("version") != toolkit_version() or idx.get("name") != name:
        return None
    fns = []
    for key in idx.get("keys", []):
        entry = _read(_folder() / f"{key}.json")
        if not entry or entry.get("version") != toolkit_version() or entry.get("key") != key:
            return None
        try:
            fns.append(_load(entry))
        except Exception:                          # a corrupt entry: rebuild, never trust
            return None
    return {"functions": fns, "payload": idx.get("payload")}


def _build_and_store(name: str, build):
    import sympy as sp
    spec = build()
    fns, keys, portable_all = [], [], True
    for args, exprs, modules, cse in spec.get("functions", []):
        fn = sp.lambdify(tuple(args), exprs, modules=modules, cse=cse)
        fns.append(fn)
        try:
            part = _portable(fn)
        except (TypeError, OSError):
            portable_all = False
            continue
        key = lambdify_key(args, exprs, modules, cse)
        keys.append(key)
        if enabled():
            _write_atomic(_folder() / f"{key}.json", {"version": toolkit_version(), "key": key, **part})
    payload = spec.get("payload")
    if enabled() and portable_all:
        _write_atomic(_index_path(name), {"version": toolkit_version(), "name": name, "keys": keys,
                                          "payload": payload})
    return {"functions": fns, "payload": payload}


def clear_memory() -> None:
    """Forget what this process has loaded (tests use it)."""
    _MEMORY.clear()


# --- cached results of computations -----------------------------------------------------------------

#: {(folder, ((file, mtime_ns, size), ...)): digest}: each folder hashed once per process while its files stay put
_DIGESTS: dict = {}


def _sources_digest(folders) -> str:
    h = hashlib.sha256()
    for folder in folders:
        folder = Path(folder)
        files = sorted(folder.rglob("*.py"))
        stamp = (str(folder), tuple((str(p), p.stat().st_mtime_ns, p.stat().st_size) for p in files))
        if stamp not in _DIGESTS:
            f = hashlib.sha256()
            for p in files:
                f.update(p.relative_to(folder).as_posix().encode())
                f.update(p.read_bytes())
            _DIGESTS[stamp] = f.hexdigest()
        h.update(_DIGESTS[stamp].encode())
    return h.hexdigest()


def _result_path(name: str, inputs: dict, sources) -> Path:
    body = json.dumps({"name": name, "inputs": inputs, "version": toolkit_version(),
                       "sources": _sources_digest(sources)}, sort_keys=True)
    return _folder() / "results" / (hashlib.sha256(body.encode()).hexdigest() + ".json")


def lookup_result(name: str, inputs: dict, sources=()) -> tuple:
    """(True, data) where cached_result(name, inputs, ..., sources) would be answered from the cache (it is on, and
    an entry made by the same code is there and passes its digest), else (False, None); computes nothing."""
    if not enabled():
        return False, None
    entry = _read(_result_path(name, inputs, sources))
    if entry is not None and entry.get("name") == name:
        return True, entry["data"]
    return False, None


def cached_result(name: str, inputs: dict, compute: Callable, sources=()):
    """compute() -> JSON-able data, cached on disk like the generated code: the entry's key is a SHA-256 of the
    name, the inputs (JSON-able), the toolkit version (theory/ and the libraries) and the source of every .py file
    under the folders `sources` (the code that computes it), so that any change to any of them computes anew.
    Written atomically with a digest; an entry that fails it is computed again, never trusted. Off with the
    cache (`enabled()`). Returns (data, hit)."""
    hit, data = lookup_result(name, inputs, sources)
    if hit:
        return data, True
    data = compute()
    if enabled():
        _write_atomic(_result_path(name, inputs, sources), {"name": name, "data": data})
    return data, False
