"""`reproduce`: run every claim, write report.json, report.md, equations.tex(.pdf) and figures/.

Everything is written into a temporary folder beside DIR and moved into place at the end, so a
failing run leaves nothing half-written.
"""
from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from rayleigh_walker.theory.machinery import codegen, latex

from rayleigh_walker.derivations import ledger
from rayleigh_walker.derivations.ledger import claims as ledger_claims
from rayleigh_walker.derivations.ledger import onebounce as ledger_onebounce
from rayleigh_walker.derivations.ledger import pathmemory as ledger_pathmemory
from rayleigh_walker.derivations import progress
from rayleigh_walker.derivations.ledger import verdicts
from rayleigh_walker.derivations.report.equations import all_equations
from rayleigh_walker.derivations.report import figures as report_figures
from rayleigh_walker.derivations.report.figures import FIGURES, MEMORY_JOBS


def pdflatex_available() -> bool:
    return shutil.which("pdflatex") is not None


def compile_pdf(tex_path: str) -> str | None:
    """Compile with pdflatex -no-shell-escape -halt-on-error in the file's folder; return the PDF path."""
    folder, name = os.path.split(os.path.abspath(tex_path))
    cmd = ["pdflatex", "-no-shell-escape", "-halt-on-error", "-interaction=nonstopmode", name]
    res = subprocess.run(cmd, cwd=folder, capture_output=True, text=True, timeout=120)
    if res.returncode != 0:
        tail = "\n".join(res.stdout.splitlines()[-15:])
        raise RuntimeError(f"pdflatex failed on {name}:\n{tail}")
    for ext in (".aux", ".log"):
        p = os.path.join(folder, name[:-4] + ext)
        if os.path.exists(p):
            os.remove(p)
    return os.path.join(folder, name[:-4] + ".pdf")


def _md_cell(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v).replace("|", "\\|").replace("\n", " ")


def markdown(rows: list[dict]) -> str:
    counts = {v: sum(r["verdict"] == v for r in rows) for v in verdicts.VERDICTS}
    out = ["# rayleigh-walker: claims ledger", "",
           "Labousse & Perrard, *Non-Hamiltonian features of a classical pilot-wave dynamics*, PRE 2014.",
           "Units of Eq. (3): time 1/omega, lengths V_0/omega; mu = log(rho)/pi, Im mu in (-1, 1]; "
           "frequencies in units of the orbital frequency.", "", verdicts.POLICY, "",
           "Verdicts: " + ", ".join(f"{v}: {n}" for v, n in counts.items()), "",
           "| id | where | paper | paper value | toolkit value | verdict | detail |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append("| " + " | ".join(_md_cell(r[k]) for k in
                                     ("id", "where", "paper", "paper_value", "toolkit_value", "verdict", "detail")) + " |")
    out += ["", "Findings: [findings.md](findings.md)", "",
            "Figures: " + ", ".join(f"[{n}](figures/{n})" for n in FIGURES), "",
            "Run ahead on a second core while the claims above were evaluated (numerics.methods.parallel.ahead): the "
            "one-bounce memory sweeps and transients (onebounce_memory.json and its figure), and the path-memory "
            "runs (the calibrated path over Me, the branches of the stated drop in a well and on a rotating bath at "
            "Me = " + ", ".join(f"{m:g}" for m in ledger_pathmemory.MAP_MEMORIES) + ", its unstable transient, the "
            "rotating bath at low memory, the onset diagrams in a well and on a rotating bath for Me in "
            f"[{ledger_pathmemory.ONSET_MEMORY[1]:g}, {ledger_pathmemory.ONSET_MEMORY[2]:g}], and the orbit diagram "
            "with lambda_max in the well). Cached on disk: the "
            "generated code, each claim's row of this table, equations.tex, each figure, the branches of the two "
            "branch figures, the two onset diagrams and the high-memory trajectory "
            "(theory.machinery.codegen.cached_result: keyed by the sources of theory/, numerics/ and derivations/, "
            "the libraries' versions and the settings, so that any change to that code computes them anew; "
            "`--no-cache` computes everything).", "",
            "Equations: [equations.tex](equations.tex)" + (" ([pdf](equations.pdf))" if pdflatex_available() else ""), ""]
    return "\n".join(out)


def findings(report: dict) -> str:
    """report/findings.md: one short paragraph per claim, generated from report.json alone."""
    out = ["# rayleigh-walker: findings", "",
           "Generated from report.json by `reproduce`; the numbers and verdicts are those of the ledger.", ""]
    for c in report["claims"]:
        line = f"- **{c['id']}** ({c['where']}): *{c['verdict']}*. {c['summary']}"
        if len(c["parts"]) > 1:
            parts = verdicts.describe_parts(verdicts.Part.from_json(p) for p in c["parts"])
            line += f" {parts[0].upper()}{parts[1:]}."
        failed = [k["description"] for k in c["checks"] if not k["passed"]]
        if failed:
            line += " Failed check: " + "; ".join(failed) + "."
        out.append(line)
    extra = report.get("beyond_the_paper", [])
    if extra:
        out += ["", "## Beyond the paper", "",
                "Results of the toolkit on questions the seed paper does not address; findings, not verdicts on it.", ""]
        out += [f"- **{b['id']}** ({b['source']}): {b['summary']}" for b in extra]
    return "\n".join(out) + "\n"


def check_writable(out_dir: str) -> None:
    """Raise OSError (one line) if out_dir cannot be created or written."""
    if not out_dir or not out_dir.strip():
        raise OSError(f"--out={out_dir!r}: empty; allowed: a folder path")
    target = os.path.abspath(out_dir)
    if os.path.exists(target) and not os.path.isdir(target):
        raise OSError(f"--out={out_dir!r}: exists and is not a directory")
    parent = target
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise OSError(f"--out={out_dir!r}: {parent!r} is not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OSError(f"--out={out_dir!r}: {parent!r} is not writable")
    try:
        probe = tempfile.mkdtemp(prefix=".rw-probe-", dir=parent)
        os.rmdir(probe)
    except OSError as err:
        raise OSError(f"--out={out_dir!r}: cannot write there ({err.strerror})") from None


#: the code a claim row, equations.tex or a figure is computed by besides theory/ (which codegen's toolkit version
#: covers): numerics/ and derivations/ (the ledger, the report, and what the report draws with)
SOURCES = (Path(ledger_claims.__file__).resolve().parents[2] / "numerics", Path(ledger.__file__).resolve().parents[1])


def _figure_inputs() -> dict:
    from importlib.metadata import version
    return {"matplotlib": version("matplotlib")}


def _entries(claims, beyond) -> dict:
    """{stage name: (inputs, compute)} of every part of the report that the results cache keeps: each claim's row
    (ledger_claims.evaluate), equations.tex, each finding beyond the paper, each figure (its files' bytes, base64)
    and onebounce_memory.json. Each is cached by codegen.cached_result, keyed by its name, its inputs, theory/,
    numerics/, derivations/ and the libraries' versions (off with --no-cache)."""
    from rayleigh_walker.numerics.studies import memory
    drawn_with = _figure_inputs()

    def figure(draw):
        def compute() -> dict:
            with tempfile.TemporaryDirectory() as scratch:
                draw(scratch)
                return {f: base64.b64encode(Path(scratch, f).read_bytes()).decode() for f in sorted(os.listdir(scratch))}
        return compute
    out = {f"claim {c.id}": ({}, (lambda c=c: ledger_claims.evaluate(c))) for c in claims}
    out["equations.tex"] = ({}, lambda: latex.document(all_equations()))
    out |= {f"beyond {b}": ({}, fn) for b, fn in beyond.items()}
    out |= {f"figure {n}": (drawn_with, figure(fn)) for n, fn in FIGURES.items()}
    out["onebounce_memory.json"] = ({"jobs": json.loads(json.dumps(MEMORY_JOBS))},
                                    lambda: memory.table(MEMORY_JOBS))
    return out


def _found(entries: dict) -> dict:
    """{stage name: its data} of the entries the results cache holds (each read once; codegen.lookup_result)."""
    out = {}
    for name, (inputs, _) in entries.items():
        hit, data = codegen.lookup_result(name, inputs, SOURCES)
        if hit:
            out[name] = data
    return out


def _cached(entries: dict, found: dict, name: str):
    """The entry's data: as found, else computed now and stored (codegen.cached_result)."""
    if name in found:
        return found[name]
    inputs, compute = entries[name]
    return codegen.cached_result(name, inputs, compute, sources=SOURCES)[0]


#: the ledgers whose claims wait for runs started ahead (the one-bounce runs, the path-memory runs)
AHEAD_LEDGERS = (ledger_onebounce.__name__, ledger_pathmemory.__name__)


def reproduce(out_dir: str, with_pdf: bool = True) -> list[dict]:
    """Write the report into out_dir (see the module docstring); progress on stderr as
    derivations.progress is configured (a bar over the stages: each claim, the equations, each figure).

    This process's BLAS is limited to one thread throughout, as every task of numerics.methods.parallel is (and
    the tests are): the second core is busy with the runs started ahead, and the matrices here (Hankel pencils of
    a few hundred, Jacobians) only gain contention from a second thread: the friction study's 30 pencils and runs
    took 10.2 s of CPU on one thread against 19.9 s on two (measured beside a second busy process)."""
    from rayleigh_walker.numerics.methods.parallel import one_blas_thread
    with one_blas_thread():
        return _reproduce(out_dir, with_pdf)


def _reproduce(out_dir: str, with_pdf: bool) -> list[dict]:
    check_writable(out_dir)
    target = os.path.abspath(out_dir)
    parent = os.path.dirname(target)
    os.makedirs(parent, exist_ok=True)
    claims = list(ledger.load().values())
    # the claims that wait for runs started ahead (below) are evaluated after the others and the equations, so that
    # this process works meanwhile instead of waiting; the report keeps the paper's order
    later = [c for c in claims if c.run.__module__ in AHEAD_LEDGERS]
    first = [c for c in claims if c not in later]
    pdf = with_pdf and pdflatex_available()
    beyond = ledger.load_beyond()
    entries = _entries(claims, beyond)
    names = ([f"claim {c.id}" for c in first] + ["equations.tex"] + (["equations.pdf"] if pdf else [])
             + [f"claim {c.id}" for c in later] + [f"beyond {b}" for b in beyond]
             + [f"figure {n}" for n in FIGURES] + ["onebounce_memory.json"])
    tmp = tempfile.mkdtemp(prefix=".rw-report-", dir=parent)
    from rayleigh_walker.numerics.studies import memory
    found = _found(entries)
    if len(found) < len(entries):                # else nothing waits for them
        memory.start_background(MEMORY_JOBS)     # the one-bounce runs, on the second core meanwhile
        # the path-memory runs (calibrated path, orbit map, transient) too, and after them the orbit diagram
        diagram = [] if f"figure {report_figures.ORBIT_DIAGRAM_FIGURE}" in found else \
            [(report_figures.ORBIT_DIAGRAM_AHEAD, report_figures.orbit_diagram_job)]
        ledger_pathmemory.start_ahead(then=diagram)
    try:
        with progress.stages(names, "reproduce") as say:
            done = {}
            for c in first:
                say(f"claim {c.id}")
                done[c.id] = _cached(entries, found, f"claim {c.id}")
            say("equations.tex")
            tex = os.path.join(tmp, "equations.tex")
            with open(tex, "w") as f:
                f.write(_cached(entries, found, "equations.tex"))
            if pdf:
                say("equations.pdf")
                compile_pdf(tex)
            for c in later:
                say(f"claim {c.id}")
                done[c.id] = _cached(entries, found, f"claim {c.id}")
            rows = [done[c.id] for c in claims]
            extra = []
            for name in beyond:
                say(f"beyond {name}")
                extra += _cached(entries, found, f"beyond {name}")
            report = {"policy": verdicts.POLICY, "claims": rows, "beyond_the_paper": extra}
            with open(os.path.join(tmp, "report.json"), "w") as f:
                json.dump(report, f, indent=2)
            with open(os.path.join(tmp, "report.md"), "w") as f:
                f.write(markdown(rows))
            with open(os.path.join(tmp, "findings.md"), "w") as f:
                f.write(findings(report))
            fig_dir = os.path.join(tmp, "figures")
            os.makedirs(fig_dir)
            for name in FIGURES:
                say(f"figure {name}")
                for f, data in _cached(entries, found, f"figure {name}").items():
                    Path(fig_dir, f).write_bytes(base64.b64decode(data))
            say("onebounce_memory.json")
            with open(os.path.join(tmp, "onebounce_memory.json"), "w") as f:
                json.dump(_cached(entries, found, "onebounce_memory.json"), f, indent=2)
        _move_into_place(tmp, target)
    finally:
        memory.cancel_background()
        ledger_pathmemory.cancel_ahead()
        report_figures.ORBIT_DIAGRAM_AHEAD.cancel()
        if os.path.exists(tmp):
            shutil.rmtree(tmp, ignore_errors=True)
    return rows


def _move_into_place(tmp: str, target: str) -> None:
    if not os.path.exists(target):
        os.rename(tmp, target)
        return
    for root, _dirs, files in os.walk(tmp):
        rel = os.path.relpath(root, tmp)
        dest = os.path.join(target, rel) if rel != "." else target
        os.makedirs(dest, exist_ok=True)
        for fn in files:
            os.replace(os.path.join(root, fn), os.path.join(dest, fn))
