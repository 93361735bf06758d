"""Pages of the documentation generated at build time, so that none of them can drift from the code.

- tutorials/: the jupytext percent files examples/tutorial_*.py (with the model files they load), copied here;
  myst-nb executes them.
- generated/derivations.md: every derived equation (theory.registry), rendered from the toolkit's own LaTeX, with
  its provenance steps and its comparison with the paper's printed form.
- generated/ledger.md, generated/findings.md: the claims ledger and the findings, written by the report's own
  functions (derivations.report.write) from report.json, and its figures.
- generated/cli.md: every command's --help from the CLI's parser.
- autodoc-process-docstring: the docstrings rendered as the plain text they are (plain_docstring).
- env-check-consistency: every public function and class of the three layers is in the API reference
  (check_api_coverage; a missing one fails the build under -W).
"""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]            # docs/
ROOT = HERE.parent
EXAMPLES = ROOT / "examples"


def _report_path() -> Path:
    return Path(os.environ.get("RAYLEIGH_WALKER_REPORT", ROOT / "report" / "report.json")).resolve()


def copy_tutorials(dest: Path) -> list[str]:
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    names = sorted(p.name for p in EXAMPLES.glob("tutorial_*.py"))
    for p in EXAMPLES.glob("*.py"):
        shutil.copy2(p, dest / p.name)
    index = ["# Tutorials", "", "Each tutorial is a jupytext percent file of `examples/`, executed when the",
             "documentation is built: what you read is what the toolkit printed. Run one yourself with",
             "`python examples/NAME.py`, or open it as a notebook with jupytext.", "", "```{toctree}",
             ":maxdepth: 1", ""] + [n[:-3] for n in names] + ["```", ""]
    (dest / "index.md").write_text("\n".join(index))
    return names


def _text(s: str) -> str:
    """Plain text of the toolkit (step descriptions, comparison details) as literal Markdown: every character that
    Markdown or MyST would read as markup escaped."""
    for ch in "\\`*_[]<>|$#{}":
        s = s.replace(ch, "\\" + ch)
    return s


def _math(tex: str) -> str:
    return "$$\n" + tex.strip() + "\n$$"


def derivations_page() -> str:
    from rayleigh_walker.theory import registry
    got = registry.derive_many(registry.DERIVATIONS)
    out = ["# The derivations", "",
           "Every equation the toolkit derives, by derivation (`theory.registry.DERIVATIONS`), rendered from the",
           "LaTeX that SymPy writes for it (`Derived.latex()`, the same as `rayleigh-walker derive --latex` and the",
           "report's `equations.tex`), with its provenance: the premises and each named step, and, where the",
           "paper prints the equation, the comparison with the printed form. Units: those of the paper's Eq. (3)",
           "(time in 1/omega, lengths in V_0/omega), except the appendix, the one-bounce and the path-memory",
           "models, which are in SI units. `rayleigh-walker derive NAME --steps` prints the same steps as text.", ""]
    seen = set()
    for name in registry.DERIVATIONS:
        results = [d for d in got[name] if d.label not in seen]
        seen |= {d.label for d in results}
        if not results:
            continue
        out += [f"## {name}", ""]
        for d in results:
            out += [f"### {d.label}", "", f"*{_text(d.paper)}*", "", _math(d.latex()), ""]
            if d.steps:
                out += ["Steps:", ""]
                for i, s in enumerate(d.steps, 1):
                    out += [f"{i}. **{s.kind}**: {_text(s.description)}", "", "   " + _math(s.latex()).replace("\n", "\n   "),
                            ""]
            if d.comparison is not None:
                verdict = "agrees with" if d.comparison.agrees else "**differs from**"
                out += [f"The paper: the derived form {verdict} the printed form", "", _math(d.comparison.latex()), "",
                        _text(d.comparison.detail), ""]
    return "\n".join(out) + "\n"


def report_pages(dest: Path) -> tuple[str, str]:
    from rayleigh_walker.derivations.report.write import findings, markdown
    path = _report_path()
    if not path.exists():
        raise RuntimeError(f"{path}: no report.json; run `make reproduce` first (or set RAYLEIGH_WALKER_REPORT)")
    report = json.loads(path.read_text())
    figures = sorted((path.parent / "figures").glob("*.png"))
    fig_dir = dest / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    for f in figures:
        shutil.copy2(f, fig_dir / f.name)
    for name in ("equations.tex", "equations.pdf"):         # the report's links to them, as downloads
        if (path.parent / name).exists():
            shutil.copy2(path.parent / name, dest / name)
    head, _, body = markdown(report["claims"]).partition("\n")
    ledger = [head, "", f"Generated when this site was built, from `report.json` ({len(report['claims'])} claims), by the",
              "report's own function: the same table as `report/report.md`.", "", body, "", "## Figures", "",
              "The report's figures (`report/figures/`).", ""]
    for f in figures:
        ledger += [f"### {f.stem}", "", f"![{f.stem}](figures/{f.name})", ""]
    return "\n".join(ledger) + "\n", findings(report)


def cli_page() -> str:
    """Every command's --help, as the CLI's own parser (derivations.cli.build_parser) prints it, 100 columns wide."""
    import argparse
    os.environ["COLUMNS"] = "100"
    from rayleigh_walker.derivations.cli import build_parser
    top = build_parser()
    sub = next(a for a in top._actions if isinstance(a, argparse._SubParsersAction))
    out = ["# CLI reference", "",
           "Generated from the command line's own parser (`rayleigh_walker.derivations.cli.build_parser`) when this",
           "site was built: each section is exactly what `rayleigh-walker COMMAND --help` prints, so it cannot drift.",
           "Units and conventions: the [conventions page](../conventions).", "", "## rayleigh-walker", "", "```text",
           top.format_help().rstrip(), "```", ""]
    for name, parser in sub.choices.items():
        out += [f"## {name}", "", "```text", parser.format_help().rstrip(), "```", ""]
    return "\n".join(out) + "\n"


def plain_docstring(app, what, name, obj, options, lines) -> None:
    """A docstring of plain text as written: its first paragraph (one line, RST markup escaped) as the summary
    that autosummary shows, the rest as a literal block (indentation and math as typed)."""
    if not lines:
        return
    text = [ln.rstrip() for ln in lines]
    while text and not text[0].strip():
        text.pop(0)
    end = next((i for i, ln in enumerate(text) if not ln.strip()), len(text))
    first = " ".join(ln.strip() for ln in text[:end])
    for ch in "\\`*_|[]<>":
        first = first.replace(ch, "\\" + ch)
    rest = text[end:]
    while rest and not rest[0].strip():
        rest.pop(0)
    lines[:] = [first] + (["", "::", ""] + ["    " + ln for ln in rest] if rest else [])


def generate(app) -> None:
    copy_tutorials(HERE / "tutorials")
    gen = HERE / "generated"
    gen.mkdir(exist_ok=True)
    (gen / "derivations.md").write_text(derivations_page())
    ledger, found = report_pages(gen)
    (gen / "ledger.md").write_text(ledger)
    (gen / "findings.md").write_text(found)
    (gen / "cli.md").write_text(cli_page())


PACKAGES = ("rayleigh_walker.theory", "rayleigh_walker.numerics", "rayleigh_walker.derivations")


def public_names() -> list[str]:
    """Every public function and class of every public module of the three layers (defined there, not imported;
    within a module's __all__ where it declares one)."""
    import importlib
    import inspect
    import pkgutil
    out = []
    for pkg_name in PACKAGES:
        pkg = importlib.import_module(pkg_name)
        mods = [pkg_name] + [m.name for m in pkgutil.walk_packages(pkg.__path__, pkg_name + ".")]
        for name in mods:
            if any(part.startswith("_") for part in name.split(".")):
                continue
            mod = importlib.import_module(name)
            declared = getattr(mod, "__all__", None)
            for attr, value in vars(mod).items():
                if attr.startswith("_") or not (inspect.isfunction(value) or inspect.isclass(value)):
                    continue
                if declared is not None and attr not in declared:
                    continue
                if getattr(value, "__module__", None) == name:
                    out.append(f"{name}.{attr}")
    return out


def check_api_coverage(app, env) -> None:
    """A public function or class that the API reference does not document is a warning (an error under -W)."""
    from sphinx.util import logging
    documented = set(env.domaindata["py"]["objects"])
    missing = [n for n in public_names() if n not in documented]
    log = logging.getLogger(__name__)
    for n in missing:
        log.warning(f"API reference: public name {n} is not documented")


def setup(app):
    app.connect("builder-inited", generate)
    app.connect("autodoc-process-docstring", plain_docstring, priority=600)
    app.connect("env-check-consistency", check_api_coverage)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
