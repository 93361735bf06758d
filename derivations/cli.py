"""The `rayleigh-walker` command.

Errors are one line on stderr and exit status 2; no user-typed string is ever sympified or
evaluated (numbers are parsed with float() only).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile

CONVENTIONS = """\
conventions:
  units       dimensionless units of the paper's Eq. (3): time in 1/omega, lengths in V_0/omega,
              speeds in V_0; Gamma = 1/(omega T_V).
  Floquet     exponents mu = log(rho)/pi (period pi of A(t)), Im mu in (-1, 1], as in Fig. 6;
              multipliers are carried as log|rho| and arg rho so nothing underflows.
  frequencies of x(t) are positive, in units of the orbital angular frequency (the paper's f/f0).
"""


class UsageError(Exception):
    pass


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2)."""

    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def _positive(name):
    from rayleigh_walker.theory.validation import ParameterError, parse_number

    def conv(text):
        try:
            return parse_number(name, text, positive=True)
        except ParameterError as err:
            raise argparse.ArgumentTypeError(str(err)) from None
    conv.__name__ = name
    return conv


def build_parser() -> Parser:
    p = Parser(prog="rayleigh-walker", formatter_class=argparse.RawDescriptionHelpFormatter,
               description="Derive, check and report the equations of Labousse & Perrard, PRE 2014 "
                           "(a walking droplet in a harmonic well as a 2D Rayleigh oscillator).",
               epilog=CONVENTIONS)
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    names = ["model", "appendix", "energy", "orbits", "linearization", "floquet"]
    d = sub.add_parser("derive", help="print or export the derived equations",
                       formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                       description="Derive the paper's equations with SymPy. NAME selects one derivation "
                                   f"({', '.join(names)}); default: all.")
    d.add_argument("name", nargs="?", choices=names, metavar="NAME", help=f"one of {', '.join(names)}")
    d.add_argument("--steps", action="store_true", help="print each derivation step by step: premise, named "
                                                         "transformations, result, comparison with the paper")
    d.add_argument("--latex", metavar="FILE", help="write a standalone amsmath LaTeX document of the equations")
    d.add_argument("--json", action="store_true",
                   help='print {"equations": [{"label", "paper", "latex", "sympy"}]}; "sympy" is srepr of the Eq')
    r = sub.add_parser("reproduce", help="run the claims ledger and write the report",
                       formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                       description="Run every claim of the ledger and write DIR/report.json, DIR/report.md, "
                                   "DIR/equations.tex (and .pdf where pdflatex exists) and DIR/figures/. "
                                   "Exits 0 when claims are refuted (a refuted claim is a finding).")
    r.add_argument("--out", default="report", metavar="DIR", help="output folder (default: report)")
    r.add_argument("--no-pdf", action="store_true", help="do not run pdflatex")
    r.add_argument("--quiet", action="store_true", help="no progress on stderr")
    f = sub.add_parser("floquet", help="Floquet exponents of the circular orbit",
                       formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                       description="Floquet exponents of the circle r = 1 at one or more Gamma. Modes: fast "
                                   "(mu_s ~ -2 Gamma + i), neutral (mu = i, rotation), slow+ and slow- "
                                   "(mu ~ +-(sqrt 2 - 1) i - 1/(2 Gamma)). 'exact' evaluates the derived roots; "
                                   "'monodromy' integrates dU/dt = A(t) U over one period pi.")
    f.add_argument("--gamma", type=_positive("gamma"), nargs="+", required=True, metavar="G",
                   help="Gamma = 1/(omega T_V) > 0, one or more")
    f.add_argument("--method", choices=["exact", "monodromy"], default="monodromy",
                   help="exact roots or structured monodromy (default)")
    f.add_argument("--json", action="store_true", help="print JSON")
    return p


def _equations(name):
    from rayleigh_walker.theory import registry
    return registry.derive(name) if name else registry.all_results()


def _atomic_write(path: str, text: str) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise OSError(f"--latex={path!r}: folder {folder!r} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=".rw-", dir=folder)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def cmd_derive(args) -> int:
    import sympy as sp
    from rayleigh_walker.theory import latex
    from rayleigh_walker.theory.derived import show
    if args.latex:
        folder = os.path.dirname(os.path.abspath(args.latex))
        if not os.path.isdir(folder):
            raise OSError(f"--latex={args.latex!r}: folder {folder!r} does not exist")
    eqs = _equations(args.name)
    if args.latex:
        _atomic_write(args.latex, latex.document(eqs))
    if args.json:
        print(json.dumps({"equations": [{"label": d.label, "paper": d.paper, "latex": d.latex(),
                                         "sympy": sp.srepr(d.equation)} for d in eqs]}, indent=2))
    elif args.steps:
        print("\n\n".join(d.render_steps() for d in eqs))
    elif not args.latex:
        for d in eqs:
            mark = "" if d.comparison is None else ("  [agrees with paper]" if d.comparison.agrees
                                                    else "  [DIFFERS from paper]")
            print(f"{d.label:28s} {d.paper}{mark}\n    {show(d.equation)}")
    return 0


def cmd_reproduce(args) -> int:
    from .report import reproduce, stderr_progress
    rows = reproduce(args.out, progress=None if args.quiet else stderr_progress, with_pdf=not args.no_pdf)
    counts = {}
    for r in rows:
        counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
    print(f"{len(rows)} claims: " + ", ".join(f"{n} {v}" for v, n in counts.items()) + f"; report in {args.out}/")
    return 0


def cmd_floquet(args) -> int:
    from rayleigh_walker.numerics import monodromy as mono
    fn = mono.monodromy if args.method == "monodromy" else mono.exact_result
    results = [fn(g).as_json() for g in args.gamma]
    if args.json:
        print(json.dumps({"results": results}, indent=2))
        return 0
    for r in results:
        print(f"Gamma = {r['gamma']:g} ({r['method']}); Liouville log det U(pi) = {r['liouville']['log_det']:.12g}, "
              f"expected {r['liouville']['expected']:.12g}")
        for e, la in zip(r["exponents"], r["log_abs_multipliers"]):
            print(f"  {e['mode']:8s} mu = {e['re']:+.12e} {e['im']:+.12f} i   log|rho| = {la:+.6e}")
    return 0


COMMANDS = {"derive": cmd_derive, "reproduce": cmd_reproduce, "floquet": cmd_floquet}


def main(argv=None) -> int:
    from rayleigh_walker.theory.validation import ParameterError
    try:
        args = build_parser().parse_args(argv)
        return COMMANDS[args.command](args)
    except UsageError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except (ParameterError, OSError) as err:
        print(f"rayleigh-walker: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rayleigh-walker: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
