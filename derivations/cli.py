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
    names = ["model", "appendix", "energy", "orbits", "linearization", "floquet", "tones"]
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

    def initial_args(sp_):
        sp_.add_argument("--gamma", type=_positive("gamma"), required=True, metavar="G", help="Gamma = 1/(omega T_V) > 0")
        sp_.add_argument("--initial", type=_real("initial"), nargs=4, required=True, metavar=("X", "Y", "VX", "VY"),
                         help="initial position (units V_0/omega) and velocity (units V_0)")
        sp_.add_argument("--t-max", type=_positive("t-max"), required=True, metavar="T",
                         help="duration, in units of 1/omega (one orbit is 2 pi)")
        sp_.add_argument("--rtol", type=_positive("rtol"), default=1e-10, help="DOP853 relative tolerance (default 1e-10)")
    tr = sub.add_parser("transient", help="integrate Eq. (3) from an initial condition",
                        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                        description="Integrate the dimensionless Rayleigh oscillator Eq. (3) with DOP853 (dense "
                                    "output) and report the approach to the circle r = 1, |v| = 1.")
    initial_args(tr)
    tr.add_argument("--samples", type=_count("samples"), default=1001, help="output samples (default 1001)")
    tr.add_argument("--json", action="store_true", help="print JSON with the sampled trajectory")
    tr.add_argument("--csv", metavar="FILE", help="write t,x,y,vx,vy,r,v,E as CSV")
    spc = sub.add_parser("spectrum", help="tones of x(t) in a transient (matrix pencil)",
                         formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                         description="Integrate Eq. (3), sample x(t) uniformly (dt = 0.05) on [t-min, t-max] and "
                                     "estimate its damped tones with the matrix pencil method; each tone is matched "
                                     "to the harmonic-balance families (rayleigh-walker tones) or marked unidentified.")
    initial_args(spc)
    spc.add_argument("--t-min", type=_real("t-min"), default=0.0, help="start of the analysis window (default 0)")
    spc.add_argument("--order", type=_count("order"), default=3, help="harmonic-balance order of the predictions (default 3)")
    spc.add_argument("--json", action="store_true", help='print {"tones": [{"frequency", "decay", "amplitude", '
                                                          '"phase", "identified_as"}]}')
    tn = sub.add_parser("tones", help="frequencies and decay rates of x(t) from the harmonic balance",
                        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                        description="Tones of x(t) about the circle predicted by the expansion to order eps^N: "
                                    "combinations of the linear exponents.")
    tn.add_argument("--gamma", type=_positive("gamma"), required=True, metavar="G", help="Gamma > 0")
    tn.add_argument("--order", type=_count("order"), default=3, metavar="N", help="expansion order N >= 1 (default 3)")
    tn.add_argument("--json", action="store_true", help='print {"tones": [{"frequency", "decay", "order", "origin"}]}')
    return p


def _real(name):
    from rayleigh_walker.theory.validation import ParameterError, parse_number

    def conv(text):
        try:
            return parse_number(name, text)
        except ParameterError as err:
            raise argparse.ArgumentTypeError(str(err)) from None
    conv.__name__ = name
    return conv


def _count(name, lo=1, hi=10**7):
    def conv(text):
        try:
            v = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name}={text!r}: not a whole number; allowed: {lo}..{hi}") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{name}={v}: allowed: {lo}..{hi}")
        return v
    conv.__name__ = name
    return conv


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


def _integrate(args, t_eval=None):
    from rayleigh_walker.numerics import ode
    x, y, vx, vy = args.initial
    return ode.integrate(args.gamma, (x, vx, y, vy), args.t_max, t_eval=t_eval, rtol=args.rtol,
                         atol=args.rtol * 1e-2)


def cmd_transient(args) -> int:
    import numpy as np
    if args.csv:
        folder = os.path.dirname(os.path.abspath(args.csv))
        if not os.path.isdir(folder):
            raise OSError(f"--csv={args.csv!r}: folder {folder!r} does not exist")
    tr = _integrate(args)
    t = np.linspace(0, args.t_max, args.samples)
    s = tr.sol(t)
    r, v = np.hypot(s[0], s[2]), np.hypot(s[1], s[3])
    E = 0.5 * (r**2 + v**2)
    if args.csv:
        rows = ["t,x,y,vx,vy,r,v,E"] + [",".join(f"{c:.12g}" for c in row)
                                         for row in zip(t, s[0], s[2], s[1], s[3], r, v, E)]
        _atomic_write(args.csv, "\n".join(rows) + "\n")
    summary = {"gamma": args.gamma, "initial": list(args.initial), "t_max": args.t_max, "rtol": tr.rtol,
               "atol": tr.atol, "method": tr.method, "units": tr.units,
               "final": {"r": float(r[-1]), "v": float(v[-1]), "E": float(E[-1])}}
    if args.json:
        summary["samples"] = {"t": t.tolist(), "x": s[0].tolist(), "y": s[2].tolist(), "vx": s[1].tolist(),
                              "vy": s[3].tolist()}
        print(json.dumps(summary))
    else:
        print(f"Gamma = {args.gamma:g}, t in [0, {args.t_max:g}] (1/omega), DOP853 rtol {tr.rtol:g}: "
              f"final r = {r[-1]:.10f}, |v| = {v[-1]:.10f}, E = {E[-1]:.10f}" + (f"; CSV in {args.csv}" if args.csv else ""))
    return 0


def predicted_tones(gamma: float, order: int) -> list[dict]:
    """Harmonic-balance tones of x(t), without the rotation repeats (a lower-order tone times a_0)."""
    from rayleigh_walker.theory import tones
    return [r for r in tones.lambdified_tones(order)(gamma) if not r["rotation"]]


def cmd_spectrum(args) -> int:
    import numpy as np
    from rayleigh_walker.numerics import identify, spectral
    from rayleigh_walker.theory.validation import ParameterError
    if not 0 <= args.t_min < args.t_max:
        raise ParameterError(f"t-min={args.t_min:g}: allowed: 0 <= t-min < t-max = {args.t_max:g}")
    dt = 0.05
    n = int(round((args.t_max - args.t_min) / dt)) + 1
    if n < 64:
        raise ParameterError(f"t-max={args.t_max:g}: window too short for a spectrum; allowed: t-max - t-min >= 3.2")
    t = np.linspace(args.t_min, args.t_max, n)
    tr = _integrate(args)
    x = tr.sol(t)[0]
    found = spectral.estimate_tones(t, x)
    ids = identify.identify(found, predicted_tones(args.gamma, args.order))
    if args.json:
        print(json.dumps({"gamma": args.gamma, "window": [args.t_min, args.t_max], "dt": float(t[1] - t[0]),
                          "tones": [i.as_json() for i in ids]}, indent=2))
    else:
        print(f"x(t) tones, Gamma = {args.gamma:g}, window [{args.t_min:g}, {args.t_max:g}]:")
        for i in ids:
            print(f"  f = {i.frequency:.8f} +- {i.frequency_err:.1e}  decay = {i.decay:+.6e}  a = {i.amplitude:.3e}  "
                  f"-> {i.identified_as or 'unidentified'}")
    return 0


def cmd_tones(args) -> int:
    rows = predicted_tones(args.gamma, args.order)
    if args.json:
        print(json.dumps({"gamma": args.gamma, "order": args.order,
                          "tones": [{"frequency": float(r["frequency"]), "decay": float(r["decay"]),
                                     "order": int(r["order"]), "origin": r["origin"]} for r in rows]}, indent=2))
    else:
        print(f"tones of x(t) about the circle, Gamma = {args.gamma:g}, to order {args.order}:")
        for r in rows:
            print(f"  order {r['order']}  {r['origin']:24s} f = {float(r['frequency']):.8f}  decay = {float(r['decay']):.6e}")
    return 0


COMMANDS = {"derive": cmd_derive, "reproduce": cmd_reproduce, "floquet": cmd_floquet, "transient": cmd_transient,
            "spectrum": cmd_spectrum, "tones": cmd_tones}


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
