"""The `rayleigh-walker` command.

Bad input is one line on stderr and exit status 2; a failure of the computation itself (solver,
overflow) is one line and status 1. No user-typed string is ever sympified or evaluated (numbers
are parsed with float() only).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from contextlib import contextmanager

# the linear algebra here is on small matrices (4x4 to a few hundred): threaded BLAS only adds
# contention, worst when reproduce and the derivations run a second process (set before numpy loads)
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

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


def _number(name, **checks):
    """argparse type: a finite number parsed with float() only, checked by finite_real(**checks)."""
    from rayleigh_walker.theory.machinery.validation import ParameterError, parse_number

    def conv(text):
        try:
            return parse_number(name, text, **checks)
        except ParameterError as err:
            raise argparse.ArgumentTypeError(str(err)) from None
    conv.__name__ = name
    return conv


def _positive(name):
    return _number(name, positive=True)


def _real(name):
    return _number(name)


def build_parser() -> Parser:
    p = Parser(prog="rayleigh-walker", formatter_class=argparse.RawDescriptionHelpFormatter,
               description="Derive, check and report the equations of Labousse & Perrard, PRE 2014 "
                           "(a walking droplet in a harmonic well as a 2D Rayleigh oscillator).",
               epilog=CONVENTIONS)
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True
    from rayleigh_walker.theory.registry import DERIVATIONS
    names = list(DERIVATIONS)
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
                                   "DIR/findings.md, DIR/equations.tex (and .pdf where pdflatex exists) and "
                                   "DIR/figures/. Exits 0 when claims are refuted (a refuted claim is a finding) "
                                   "and 1 when an independent check failed ('check failed': the report is still "
                                   "written).")
    r.add_argument("--out", default="report", metavar="DIR", help="output folder (default: report)")
    r.add_argument("--no-pdf", action="store_true", help="do not run pdflatex")
    f = sub.add_parser("floquet", help="Floquet exponents of the circular orbit",
                       formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                       description="Floquet exponents of the circle r = 1 at one or more Gamma. Modes: fast "
                                   "(mu_s ~ -2 Gamma + i), neutral (mu = i, rotation), slow+ and slow- "
                                   "(mu ~ +-(sqrt 2 - 1) i - 1/(2 Gamma)). 'exact' evaluates the derived roots; "
                                   "'monodromy' integrates dU/dt = A(t) U over one period pi.")
    f.add_argument("--gamma", type=_positive("gamma"), nargs="+", required=True, metavar="G",
                   help=f"Gamma = 1/(omega T_V) > 0, one or more (monodromy: {GAMMA_MONODROMY[0]:g} to "
                        f"{GAMMA_MONODROMY[1]:g}; exact: any positive double)")
    f.add_argument("--method", choices=["exact", "monodromy"], default="monodromy",
                   help="exact roots or structured monodromy (default)")
    f.add_argument("--json", action="store_true", help="print JSON")

    def initial_args(sp_):
        sp_.add_argument("--gamma", type=_positive("gamma"), required=True, metavar="G",
                         help=f"Gamma = 1/(omega T_V), 0 < G <= {GAMMA_ODE_MAX:g}")
        sp_.add_argument("--initial", type=_bounded("initial", -INITIAL_MAX, INITIAL_MAX), nargs=4, required=True,
                         metavar=("X", "Y", "VX", "VY"),
                         help=f"initial position (units V_0/omega) and velocity (units V_0), each within "
                              f"+-{INITIAL_MAX:g}")
        sp_.add_argument("--t-max", type=_positive("t-max"), required=True, metavar="T",
                         help=f"duration, in units of 1/omega (one orbit is 2 pi); G * T <= {GAMMA_T_MAX:g}")
        sp_.add_argument("--rtol", type=_bounded("rtol", *RTOL), default=1e-10,
                         help=f"DOP853 relative tolerance, {RTOL[0]:g} to {RTOL[1]:g} (default 1e-10; atol = rtol/100)")
    tr = sub.add_parser("transient", help="integrate Eq. (3) from an initial condition",
                        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                        description="Integrate the dimensionless Rayleigh oscillator Eq. (3) with DOP853 (dense "
                                    "output) and report the approach to the circle r = 1, |v| = 1.")
    initial_args(tr)
    tr.add_argument("--samples", type=_count("samples", lo=2, hi=10**6), default=1001,
                    help="output samples, 2 to 10^6, evenly spaced on [0, T] (default 1001)")
    tr.add_argument("--json", action="store_true", help="print JSON with the sampled trajectory")
    tr.add_argument("--csv", metavar="FILE", help="write t,x,y,vx,vy,r,v,E as CSV")
    spc = sub.add_parser("spectrum", help="tones of x(t) in a transient (matrix pencil)",
                         formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                         description="Integrate Eq. (3), sample x(t) uniformly (dt = 0.05) on [t-min, t-max] and "
                                     "estimate its damped tones with the matrix pencil method; each tone is matched "
                                     "to the harmonic-balance families (rayleigh-walker tones) or marked unidentified.")
    initial_args(spc)
    spc.add_argument("--t-min", type=_real("t-min"), default=0.0, help="start of the analysis window (default 0)")
    spc.add_argument("--order", type=_count("order", hi=ORDER_MAX), default=3,
                     help=f"harmonic-balance order of the predictions, 1 to {ORDER_MAX} (default 3)")
    spc.add_argument("--json", action="store_true", help='print {"tones": [{"frequency", "decay", "amplitude", '
                                                          '"phase", "identified_as"}]}')
    tn = sub.add_parser("tones", help="frequencies and decay rates of x(t) from the harmonic balance",
                        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=CONVENTIONS,
                        description="Tones of x(t) about the circle predicted by the expansion to order eps^N: "
                                    "combinations of the linear exponents.")
    tn.add_argument("--gamma", type=_positive("gamma"), required=True, metavar="G", help="Gamma > 0")
    tn.add_argument("--order", type=_count("order", hi=ORDER_MAX), default=3, metavar="N",
                    help=f"expansion order, 1 <= N <= {ORDER_MAX} (default 3)")
    tn.add_argument("--json", action="store_true", help='print {"tones": [{"frequency", "decay", "order", "origin"}]}')
    orbit_parser(sub)
    analyze_parser(sub)
    branches_parser(sub)
    trajectory_parser(sub)
    statistics_parser(sub)
    for name, sp_ in sub.choices.items():
        run_options(sp_, sweeps=name in SWEEPS)
    return p


#: the commands that map work over many tasks (numerics.methods.parallel): they take --workers and --scheduler
SWEEPS = ("floquet", "reproduce", "branches", "trajectory")


def run_options(sp_, sweeps: bool) -> None:
    """Options of every command: the cache of generated code and progress; for sweeps, where they run."""
    g = sp_.add_argument_group("run options")
    g.add_argument("--no-cache", action="store_true",
                   help="do not read or write the cache of generated code ($XDG_CACHE_HOME/rayleigh-walker, "
                        "else ~/.cache/rayleigh-walker; also RAYLEIGH_WALKER_NO_CACHE=1)")
    g.add_argument("--quiet", action="store_true", help="no progress on stderr")
    g.add_argument("--progress", action="store_true",
                   help="progress on stderr even when it is not a terminal (default: only on a terminal)")
    if sweeps:
        g.add_argument("--workers", type=_count("workers", hi=4096), default=None, metavar="N",
                       help="local worker processes (default: one per core; 1: serial, in this process)")
        g.add_argument("--scheduler", metavar="ADDRESS", default=None,
                       help="run the tasks on a running Dask scheduler, e.g. tcp://10.0.0.1:8786 (needs "
                            "pip install 'rayleigh-walker[distributed]'); results equal the serial ones")


ORBIT_HELP = """Circular orbits of a walker in the harmonic well -kappa r, in SI units.

models:
  one-bounce   m dV/dt = -kappa r - mu_0 V - C grad h, h = h_0 J_0(k_F |x - r(t - T_F)|) at x = r(t):
               the appendix's premise without its truncations (a delay equation). The orbit solves
               kappa = m Omega^2 + mu_0 Omega tan(Omega T_F/2) and the tangential balance
               mu_0 R Omega = C h_0 k_F J_1(2 k_F R sin(Omega T_F/2)) cos(Omega T_F/2).
  rayleigh     Eq. (2) with the appendix's gamma_0 = C h_0 k_F^2 T_F/2 - mu_0 and V_0 (cubic
               truncation), T_V = m/gamma_0: R = V_0/omega, Omega = omega = sqrt(kappa/m).
  path-memory  m x'' + D x' = -m g grad h - kappa x, h = (A/T_F) integral_0^oo J_0(k_F |x - x(t - s)|)
               exp(-s/(T_F Me)) ds (Oza et al. 2013): every circular orbit with radius <= --max-radius
               (default 3 lambda_F), in ascending radius; several at high memory (quantised orbits).

output (--json): {{"free_speed" [m/s], "orbits": [{{"radius" [m], "orbital_frequency" [rad/s, angular],
"speed" [m/s], "stable", "rightmost_root": {{"re", "im"}} [1/s]}}]}}; one orbit for one-bounce and
rayleigh. stable: every characteristic root of the linearisation about the orbit (frame rotating with
it) has Re < 0 except the rotation root lambda = 0; rightmost_root is the rightmost other one (of a
pair, Im >= 0). Roots: one-bounce, pseudospectral and polished at 30 digits; rayleigh, of
lambda (lambda^3 + 2 Gamma lambda^2 + 4 lambda + 4 Gamma); path-memory, the zeros of the characteristic
function counted by the argument principle right of -1/(2 T_F Me) and polished by Newton (null where
none but the rotation root lies there). free_speed: the exact straight-walking speed, 0 below the
walking threshold (path-memory: the orbits are then the non-walking ones, if any).

defaults: one-bounce and rayleigh, the paper's drop: T_F = {T_F} and lambda_F = {lambda_F} (k_F = 2 pi/lambda_F),
D = {D} with rho = {rho:g} kg/m^3 (assumed: the paper gives no density), mu_0 and C h_0 such that
T_V = m/gamma_0 = {T_V} and the exact free speed is {V}, kappa = m omega^2 with Gamma = 1/(omega T_V) =
{Gamma}. path-memory: the stated drop of theory/paper/pathmemory.py, {pm}. An option replaces that one number; the
others keep their defaults (nothing is recalibrated).
"""


def _orbit_help() -> str:
    """The orbit command's description, with the defaults read from the models (on --help only)."""
    import math

    from rayleigh_walker.theory import paper_code
    from rayleigh_walker.theory.paper import printed as P
    d = paper_code.pathmemory()["defaults"]
    pm = (f"m = {d['m']:g} kg, drag D = {d['D']:g} kg/s, wave amplitude A = {d['A']:g} m, "
          f"lambda_F = {2 * math.pi / d['k_F'] * 1e3:.4g} mm, T_F = {d['T_F']:g} s, Me = {d['Me']:g}, "
          f"kappa = {d['kappa']:g} N/m, g = {d['g']:g} m/s^2")
    return ORBIT_HELP.format(T_F=P.T_F, lambda_F=P.LAMBDA_F, D=P.DROP_DIAMETER.text + " um", rho=P.ASSUMED_DENSITY,
                             T_V=f"{P.T_V.text} s", V=P.DROP_SPEED, Gamma=P.GAMMA_EXPERIMENT.text, pm=pm)


#: orbit options -> (dest, unit, the models that take it)
ORBIT_OPTIONS = (("--mass", "mass", "kg", ("one-bounce", "rayleigh", "path-memory")),
                 ("--drag", "drag", "kg/s", ("one-bounce", "rayleigh", "path-memory")),
                 ("--wave-coupling", "wave_coupling", "N m", ("one-bounce", "rayleigh")),
                 ("--wave-amplitude", "wave_amplitude", "m", ("path-memory",)),
                 ("--k-faraday", "k_faraday", "1/m", ("one-bounce", "rayleigh", "path-memory")),
                 ("--t-faraday", "t_faraday", "s", ("one-bounce", "rayleigh", "path-memory")),
                 ("--memory", "memory", "", ("path-memory",)),
                 ("--kappa", "kappa", "N/m", ("one-bounce", "rayleigh", "path-memory")),
                 ("--gravity", "gravity", "m/s^2", ("path-memory",)),
                 ("--max-radius", "max_radius", "m", ("path-memory",)))
ORBIT_HELPS = {"--mass": "m", "--drag": "the drag coefficient (one-bounce: mu_0; path-memory: D)",
               "--wave-coupling": "C h_0, the product (the wave force is -C grad h)",
               "--wave-amplitude": "A, the wave amplitude", "--k-faraday": "k_F = 2 pi/lambda_F",
               "--t-faraday": "T_F, the Faraday period", "--memory": "Me, the memory parameter (T_M = T_F Me)",
               "--kappa": "the well stiffness", "--gravity": "g", "--max-radius": "the largest orbit radius sought"}


def orbit_parser(sub):
    o = sub.add_parser("orbit", help="circular orbits of the one-bounce, Rayleigh or path-memory model (SI units)",
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    plain = o.format_help

    def format_help():                  # the description reads the defaults only when help is printed
        o.description = _orbit_help()
        return plain()
    o.format_help = format_help
    o.add_argument("--model", choices=["rayleigh", "one-bounce", "path-memory"], required=True,
                   help="one-bounce delay model, its Rayleigh reduction, or the path-memory model")
    for opt, dest, unit, models in ORBIT_OPTIONS:
        o.add_argument(opt, dest=dest, type=_positive(opt.lstrip("-")), default=None, metavar=opt[2:].upper(),
                       help=f"{ORBIT_HELPS[opt]}" + (f" [{unit}]" if unit else "") + " > 0"
                       + ("" if len(models) == 3 else f" ({', '.join(models)} only)"))
    o.add_argument("--json", action="store_true",
                   help='print {"free_speed", "orbits": [{"radius", "orbital_frequency", "speed", "stable", '
                        '"rightmost_root": {"re", "im"}}]} (SI: m/s, m, rad/s, m/s, 1/s)')


ANALYZE_HELP = """The whole analysis of a planar, rotation-equivariant walker x'' = a(x, v; parameters).

Give a built-in model (--model NAME) or a Python file that defines MODEL = PlanarModel(...) (--model-file;
see examples/my_model.py). Steps: rotation equivariance proved symbolically (a model that is not
equivariant is refused, naming the failing term) and chirality; the circular orbits of both senses
(closed form where SymPy finds one, polished numerical roots otherwise); the linearisation in the
co-rotating frame and its characteristic polynomial; the characteristic roots at a precision sized to
the parameters, the rotation root identified by its eigenvector, stability, Floquet exponents and a
numerical monodromy of the inertial A(t) as the independent check; the tones of x(t) to order N.

A model with a memory term (x'' = a + integral b(x, v, x(t - sigma)) w(sigma) d sigma, w = c e^{{-alpha sigma}}):
the orbits with radius up to --max-radius and speeds in the model's search range, from the balances' memory
integrals reduced exactly to one period; stability from the zeros of the co-rotating characteristic function,
counted by the argument principle in a stated box (`box`: no zero right of it has |s| > bound) and polished;
the neutral roots (the rotation, and the translations +-i Omega for a translation-invariant model) named.

conventions:
  units       the model's own (the paper's model: time 1/omega, lengths V_0/omega).
  sense       +1 counter-clockwise, -1 clockwise.
  roots       characteristic_roots: every eigenvalue s of the co-rotating linearisation, the rotation
              root 0 included (rotation_root is its index); the paper's mu = s + i.
  stable      every root except the rotation root has Re < 0.
  Floquet     mu = s/Omega + i, Im mu in (-1, 1] (units of the orbital frequency; A(t) has period pi/Omega).
  tones       frequencies of x(t) in units of the orbital frequency (positive), decays in 1/time.

built-in models: {models}
output (--json): {{"model", "chiral", "parameters", "orbits": [{{"sense", "radius", "speed",
  "orbital_frequency", "characteristic_roots": [{{"re", "im"}}], "stable", "rotation_root",
  "floquet_exponents", "checks", "rightmost_root", "tones"}}], "equations": [{{"label", "latex", "sympy"}}],
  "notes"}}; a memory model adds "translation_invariant" and, per orbit, "box", "neutral_roots",
  "wobble_frequency" (|Im s + sense Omega| of a complex rightmost root: the inertial frame) and "unstable_count".
"""


def _model_options(parser) -> None:
    """--model NAME | --model-file PATH, one of them required."""
    from rayleigh_walker.theory.models import BUILTIN       # a dict of names: no SymPy
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--model", choices=list(BUILTIN), metavar="NAME", help=f"a built-in model: {', '.join(BUILTIN)}")
    which.add_argument("--model-file", metavar="PATH", help="a Python file that sets MODEL = PlanarModel(...)")


def analyze_parser(sub):
    from rayleigh_walker.theory.models import BUILTIN       # a dict of names: no SymPy
    a = sub.add_parser("analyze", help="the whole analysis of a model (built-in or your own file)",
                       formatter_class=argparse.RawDescriptionHelpFormatter,
                       description=ANALYZE_HELP.format(models=", ".join(BUILTIN)))
    _model_options(a)
    a.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter value (a number; repeat for several); the rest keep the model's defaults")
    a.add_argument("--order", type=_count("order", hi=ORDER_MAX), default=3, metavar="N",
                   help=f"order of the tone expansion, 1 to {ORDER_MAX} (default 3)")
    a.add_argument("--json", action="store_true", help="print JSON (see above)")
    a.add_argument("--steps", action="store_true", help="print every derivation step by step")
    a.add_argument("--latex", metavar="FILE", help="write a standalone LaTeX document of the derived equations")
    a.add_argument("--max-radius", type=float, metavar="R",
                   help="a memory model: the largest orbit radius sought, in the model's units, > 0 (default: the "
                        "model's search radius)")


BRANCHES_HELP = """Branches of circular orbits against one parameter, with their stability.

At N values of the varied parameter (LO and HI included, linearly spaced) every orbit is found and its
stability decided as by `analyze` (without the tone expansion and the monodromy check), and the orbits of
neighbouring values are joined into branches by continuity in radius. Each point is stable, unstable (a
real root right of the imaginary axis) or oscillatory (unstable through a complex pair: the orbit wobbles;
wobble_frequency is the frequency |Im s + sense Omega| of x(t) in the model's frame). The values run as
tasks of one map (--workers, --scheduler); the result does not depend on where they ran.

units: the model's own; sense +1 counter-clockwise; roots s of the co-rotating linearisation.
output (--json): {"model", "vary": {"name", "lo", "hi", "n"}, "parameters", "values",
  "branches": [{"sense", "points": [{"value", "radius", "orbital_frequency", "stable", "kind",
  "rightmost_root": {"re", "im"}, "wobble_frequency"}]}]}.
--plot FILE: radius against the parameter; stable solid, unstable dashed, oscillatory dotted.
"""


def branches_parser(sub):
    b = sub.add_parser("branches", help="branches of orbits against one parameter, with their stability",
                       formatter_class=argparse.RawDescriptionHelpFormatter, description=BRANCHES_HELP)
    _model_options(b)
    b.add_argument("--vary", required=True, metavar="NAME=LO:HI:N",
                   help="the parameter varied, from LO to HI (LO < HI) at N values, 2 <= N <= 10^4")
    b.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="another parameter's value (repeat for several); the rest keep the model's defaults")
    b.add_argument("--max-radius", type=float, metavar="R",
                   help="a memory model: the largest orbit radius sought, > 0 (default: the model's search radius)")
    b.add_argument("--json", action="store_true", help="print JSON (see above)")
    b.add_argument("--plot", metavar="FILE", help="write the figure (PNG)")


TRAJECTORY_HELP = """A trajectory of a memory model, long enough for the statistics the experiments study.

method auto (default): modes where the mode form applies, else history; meta.method says which ran, and
meta.method_reason why.
method modes: where the memory integrand is c grad J_0(k |x - x(t - sigma)|) (the path memory in any
potential or frame), the wave field on N plane-wave directions with linear amplitude ODEs (derived:
theory.steps.modes): an ODE of 4 + 2N states, whose cost per step does not grow with the memory, advanced by
an adaptive, error-controlled integrator with dense output: --backend jax, diffrax's Dopri8 compiled by JAX
(the `fast` extra; its first run in a process compiles for a few seconds, cached on disk), or --backend scipy,
scipy's DOP853; auto (default) takes jax where installed. N is chosen so that the rule's error on the memory
force is below 1e-12 of its scale for every past inside --max-radius (the bound is derived: Bessel functions
of order 2N at k 2 R_max). A drop that leaves --max-radius stops the run with an error (exit 1): run again
with a larger radius; N does not grow on its own.
method history: any memory model (any integrand and weight): RK4 at a fixed step with the stored past
(numerics.methods.history; order 4, no error control: the step resolves the memory time, the local rates and
the orbit), from an orbit or a still start; the independent reference of modes. Its cost grows with the memory.

starts: orbit:K, the K-th orbit of `analyze`'s list for these parameters (1-based: sense +1 first, then -1,
each ascending in radius), at angle 0 with its exact past; still, a drop at --position and --velocity on a
calm bath (no past). --kick EPS multiplies the position at t = 0 by 1 + EPS.

units: the model's own (SI for the path memory: m, s); sense +1 counter-clockwise.
output: --out FILE.npz with arrays t, x, y, vx, vy (--samples-per-second, default 10 per unit of time) and meta
(JSON: model, parameters, method, rtol, directions, error bound, toolkit version); --json prints the meta,
with integration_seconds (the integrator's own time, set-up excluded). Nothing is written on failure.
"""


def trajectory_parser(sub):
    t = sub.add_parser("trajectory", help="a long trajectory of a memory model (mode form: diffrax or DOP853)",
                       formatter_class=argparse.RawDescriptionHelpFormatter, description=TRAJECTORY_HELP)
    _model_options(t)
    t.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter value (repeat for several); the rest keep the model's defaults")
    t.add_argument("--t-max", type=float, required=True, metavar="T", help="duration, in the model's time unit, > 0")
    t.add_argument("--start", default="orbit:1", metavar="orbit:K|still", help="orbit:K (default orbit:1) or still")
    t.add_argument("--position", type=float, nargs=2, default=(0.0, 0.0), metavar=("X", "Y"),
                   help="with --start still: the position at t = 0 (default 0 0)")
    t.add_argument("--velocity", type=float, nargs=2, default=(0.0, 0.0), metavar=("VX", "VY"),
                   help="with --start still: the velocity at t = 0 (default 0 0)")
    t.add_argument("--kick", type=float, default=0.0, metavar="EPS", help="position at t = 0 times 1 + EPS (default 0)")
    t.add_argument("--max-radius", type=float, metavar="R",
                   help="the disc the drop must stay in, > 0 (default: the model's search radius)")
    t.add_argument("--method", choices=("auto", "modes", "history"), default="auto",
                   help="auto (default: modes where the mode form applies, else history), modes or history")
    t.add_argument("--backend", choices=("auto", "scipy", "jax"), default="auto",
                   help="the mode ODE's integrator: scipy (DOP853), jax (diffrax Dopri8 compiled by JAX, the `fast` "
                        "extra) or auto (jax where installed; default)")
    t.add_argument("--rtol", type=float, default=1e-10, metavar="R", help="DOP853's relative tolerance, 1e-13 to 1e-3 "
                   "(default 1e-10)")
    t.add_argument("--samples-per-second", type=float, default=10.0, metavar="N",
                   help="output samples per unit of time (default 10)")
    t.add_argument("--out", required=True, metavar="FILE.npz", help="the trajectory file (an ensemble: FILE_0000.npz, "
                   "FILE_0001.npz, ...)")
    t.add_argument("--json", action="store_true", help="print the run's meta as JSON (an ensemble: {\"runs\": [...]})")
    t.add_argument("--ensemble", type=_count("ensemble", hi=10**5), default=None, metavar="N",
                   help="N trajectories with kicks spread over [EPS - S, EPS + S] (--kick-spread S), one file each, "
                        "as tasks of one map (--workers, --scheduler)")
    t.add_argument("--kick-spread", type=float, default=0.0, metavar="S", help="with --ensemble: the half-width of "
                   "the kicks (default 0)")


def cmd_trajectory(args) -> int:
    from rayleigh_walker.derivations import trajectories as TJ
    from rayleigh_walker.derivations.progress import counter
    from rayleigh_walker.theory import compiled
    _check_output_file("--out", args.out)
    if not args.out.endswith(".npz"):
        from rayleigh_walker.theory.machinery.validation import ParameterError
        raise ParameterError(f"out={args.out!r}: allowed: a file name ending in .npz")
    given = _assignments(args.set)
    cm = compiled.builtin(args.model) if args.model else compiled.from_file(args.model_file)
    cm.values(**given)
    options = dict(t_max=args.t_max, start=args.start, position=args.position, velocity=args.velocity,
                   max_radius=args.max_radius, method=args.method, rtol=args.rtol,
                   samples_per_second=args.samples_per_second, backend=args.backend)
    if args.ensemble:
        from rayleigh_walker.theory.machinery.validation import finite_real
        spread = finite_real("kick-spread", args.kick_spread)
        kicks = TJ.ensemble_kicks(args.kick, spread, args.ensemble)
        TJ.parse_start(args.start)
        model = ("builtin", args.model) if args.model else ("file", os.path.abspath(args.model_file))
        with counter("ensemble", len(kicks)) as tick:
            metas = TJ.ensemble(model, given, options, kicks, args.out, progress=tick)
        if args.json:
            print(json.dumps({"runs": metas}, indent=2))
        else:
            print(f"{len(metas)} trajectories -> {metas[0]['file']} ... {metas[-1]['file']}")
        return 0
    with counter("trajectory", 50) as tick:
        arrays, meta = TJ.run(cm, given, kick=args.kick, progress=tick, **options)
    TJ.write_npz(args.out, arrays, meta)
    if args.json:
        print(json.dumps(meta, indent=2))
    else:
        print(f"{meta['method']}: {arrays['t'].size} samples to t = {args.t_max:g} in {meta['integration_seconds']:.2f} s "
              f"-> {args.out}")
    return 0


STATISTICS_HELP = """Statistics of trajectory files (`trajectory --out`): the histograms of the radius r and of the
angular momentum per unit mass L = x v_y - y v_x, their means (mean_radius, mean_angular_momentum), and the means
over sliding windows of 3 memory times (half-overlapping) with their joint distribution; model units.
--skip T drops t < T of every file (the transient). --json prints everything; --plot FILE draws three panels.
"""


def statistics_parser(sub):
    s = sub.add_parser("statistics", help="histograms of radius and angular momentum of trajectory files",
                       formatter_class=argparse.RawDescriptionHelpFormatter, description=STATISTICS_HELP)
    s.add_argument("files", nargs="+", metavar="FILE.npz")
    s.add_argument("--skip", type=float, default=0.0, metavar="T", help="drop t < T (default 0)")
    s.add_argument("--json", action="store_true", help="print the statistics as JSON")
    s.add_argument("--plot", metavar="FILE", help="write the figure (PNG)")


def cmd_statistics(args) -> int:
    from rayleigh_walker.derivations import trajectories as TJ
    if args.plot:
        _check_output_file("--plot", args.plot)
    stats = TJ.statistics(args.files, args.skip)
    if args.plot:
        TJ.plot_statistics(stats, args.plot)
    if args.json:
        print(json.dumps(stats))
    else:
        print(f"{stats['samples']} samples: mean radius {stats['mean_radius']:.6g}, mean angular momentum "
              f"{stats['mean_angular_momentum']:.6g} (model units)")
    return 0


def cmd_branches(args) -> int:
    from rayleigh_walker.derivations import branches as BR
    from rayleigh_walker.derivations.progress import counter
    from rayleigh_walker.theory import compiled
    from rayleigh_walker.theory.machinery.validation import ParameterError, finite_real
    if args.plot:
        _check_output_file("--plot", args.plot)
    if args.max_radius is not None:
        finite_real("max-radius", args.max_radius, positive=True)
    given = _assignments(args.set)
    source = ("builtin", args.model) if args.model else ("file", os.path.abspath(args.model_file))
    cm = compiled.builtin(args.model) if args.model else compiled.from_file(args.model_file)
    vary = BR.parse_vary(args.vary, cm.parameter_names)
    if vary[0] in given:
        raise ParameterError(f"--set {vary[0]}: also varied by --vary; allowed: one or the other")
    cm.values(**given)
    with counter("branches", vary[3], "value") as tick:
        res = BR.branches(source, vary, given, args.max_radius, progress=tick)
    if args.plot:
        folder = _check_output_file("--plot", args.plot)
        fd, tmp = tempfile.mkstemp(prefix=".rw-", suffix=".png", dir=folder)
        os.close(fd)
        try:
            BR.plot(res, tmp, cm.units)
            os.replace(tmp, args.plot)
        except BaseException:
            if os.path.exists(tmp):
                os.remove(tmp)
            raise
    if args.json:
        print(json.dumps(res, indent=2))
        return 0
    v = res["vary"]
    print(f"{res['model']}: {len(res['branches'])} branch(es) over {v['name']} in [{v['lo']:g}, {v['hi']:g}] "
          f"({v['n']} values)")
    for br in res["branches"]:
        pts = br["points"]
        kinds = sorted({p["kind"] for p in pts})
        print(f"  sense {br['sense']:+d}: {len(pts)} points, {v['name']} {pts[0]['value']:.6g} to "
              f"{pts[-1]['value']:.6g}, radius {pts[0]['radius']:.6g} to {pts[-1]['radius']:.6g}; {', '.join(kinds)}")
    return 0


def _assignments(items) -> dict:
    """--set NAME=VALUE ... -> {name: float}; numbers parsed with float() only (never sympified)."""
    from rayleigh_walker.theory.machinery.validation import ParameterError, parse_number
    out = {}
    for item in items:
        name, eq, text = item.partition("=")
        name = name.strip()
        if not eq or not name:
            raise ParameterError(f"--set {item!r}: allowed: NAME=VALUE, e.g. --set Gamma=2")
        if name in out:
            raise ParameterError(f"--set {name}: given twice; allowed: each parameter once")
        out[name] = parse_number(name, text.strip())
    return out


def cmd_analyze(args) -> int:
    from rayleigh_walker.theory import compiled
    if args.latex:
        _check_output_file("--latex", args.latex)
    given = _assignments(args.set)
    # a model seen before comes from the cache, without SymPy and without executing its file again;
    # a new one is compiled here (and refused, naming the term, if it is not rotation equivariant)
    cm = compiled.builtin(args.model) if args.model else compiled.from_file(args.model_file)
    cm.values(**given)                         # names and values checked before anything is evaluated
    from rayleigh_walker.derivations.analysis import analyze
    if args.max_radius is not None:
        from rayleigh_walker.theory.machinery.validation import finite_real
        finite_real("max-radius", args.max_radius, positive=True)
    res = analyze(cm, order=args.order, max_radius=args.max_radius, **given)
    if args.latex:
        _atomic_write("--latex", args.latex, res.latex_document())
    if args.json:
        print(json.dumps(res.as_json(), indent=2))
    elif args.steps:
        print(res.render_steps())
        print()
        print(res.summary())
    else:
        print(res.summary())
    return 0


#: ranges the commands are validated for (beyond them the cost or the double-precision arithmetic fails)
GAMMA_MONODROMY = (1e-6, 1e4)     # monodromy: cost grows like Gamma (intervals of length ~1/Gamma)
GAMMA_ODE_MAX = 1e4               # transient/spectrum: explicit DOP853, steps ~ 1/Gamma
GAMMA_T_MAX = 1e6                 # transient/spectrum: Gamma * t-max (the number of steps)
RTOL = (1e-13, 1e-3)
INITIAL_MAX = 1e3                 # |x|, |y|, |vx|, |vy| in units of V_0/omega and V_0
SPECTRUM_WINDOW_MAX = 1e4         # t-max - t-min; the pencil decimates to 2000 samples anyway
from rayleigh_walker.theory.machinery.expansion import MAX_ORDER as ORDER_MAX  # noqa: E402  (no SymPy)


def _bounded(name, lo, hi, why=""):
    """A finite number in [lo, hi] (lo > 0 means strictly positive below too)."""
    from rayleigh_walker.theory.machinery.validation import ParameterError, parse_number
    allowed = f"{lo:g} <= {name} <= {hi:g}" + (f" ({why})" if why else "")

    def conv(text):
        try:
            v = parse_number(name, text)
        except ParameterError:
            raise argparse.ArgumentTypeError(f"{name}={text!r}: not a finite number; allowed: {allowed}") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{name}={text}: allowed: {allowed}")
        return v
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
    if name:
        return registry.derive(name)
    from rayleigh_walker.derivations.report.equations import all_equations
    return all_equations()


def _check_output_file(option: str, path: str) -> str:
    """Refuse (OSError, one line) an output path that is a folder or lies in a missing one; return its folder.

    Called before any work, so that a bad path costs nothing and leaves nothing behind."""
    folder = os.path.dirname(os.path.abspath(path))
    if path.endswith(os.sep) or os.path.isdir(path):
        raise OSError(f"{option}={path!r}: is a folder; allowed: a file path")
    if not os.path.isdir(folder):
        raise OSError(f"{option}={path!r}: folder {folder!r} does not exist")
    return folder


def _atomic_write(option: str, path: str, text: str) -> None:
    """Write to a temporary file beside path, then rename: no half-written file on failure."""
    folder = _check_output_file(option, path)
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
    from rayleigh_walker.theory.machinery import latex
    from rayleigh_walker.theory.machinery.derived import show
    if args.latex:
        _check_output_file("--latex", args.latex)
    eqs = _equations(args.name)
    if args.latex:
        _atomic_write("--latex", args.latex, latex.document(eqs))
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
    from rayleigh_walker.derivations.report.write import reproduce
    from rayleigh_walker.derivations.ledger.verdicts import CHECK_FAILED, exit_status
    rows = reproduce(args.out, with_pdf=not args.no_pdf)
    counts = {}
    for r in rows:
        counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
    print(f"{len(rows)} claims: " + ", ".join(f"{n} {v}" for v, n in counts.items()) + f"; report in {args.out}/")
    failed = [r["id"] for r in rows if r["verdict"] == CHECK_FAILED]
    if failed:
        print(f"rayleigh-walker: failed: independent checks failed for {', '.join(failed)}; the report is written, "
              "but the toolkit cannot vouch for those numbers", file=sys.stderr)
    return exit_status(r["verdict"] for r in rows)


def cmd_floquet(args) -> int:
    from rayleigh_walker.numerics.studies import floquet as mono
    from rayleigh_walker.theory.machinery.validation import ParameterError
    if args.method == "monodromy":
        lo, hi = GAMMA_MONODROMY
        for g in args.gamma:
            if not lo <= g <= hi:
                raise ParameterError(f"gamma={g:g}: allowed with --method monodromy: {lo:g} <= gamma <= {hi:g} "
                                     "(the cost grows like gamma); --method exact takes any gamma > 0")
    from rayleigh_walker.numerics.methods.parallel import DEFAULT
    from rayleigh_walker.derivations.progress import counter
    with counter("floquet", len(args.gamma) if len(args.gamma) > 1 else 0, "Gamma") as tick:
        # exact roots take microseconds: no processes for them
        sw = mono.sweep(args.gamma, args.method, progress=tick,
                        executor=DEFAULT if args.method == "monodromy" else None)
    results = [r.as_json() for r in sw["results"]]
    if args.json:
        print(json.dumps({"results": results}, indent=2))
        return 0
    for r in results:
        print(f"Gamma = {r['gamma']:g} ({r['method']}); Liouville log det U(pi) = {r['liouville']['log_det']:.12g}, "
              f"expected {r['liouville']['expected']:.12g}")
        for e, la in zip(r["exponents"], r["log_abs_multipliers"]):
            print(f"  {e['mode']:8s} mu = {e['re']:+.12e} {e['im']:+.12f} i   log|rho| = {la:+.6e}")
    return 0


def _check_ode_args(args):
    from rayleigh_walker.theory.machinery.validation import ParameterError
    if args.gamma > GAMMA_ODE_MAX:
        raise ParameterError(f"gamma={args.gamma:g}: allowed: 0 < gamma <= {GAMMA_ODE_MAX:g} (explicit solver)")
    if args.gamma * args.t_max > GAMMA_T_MAX:
        raise ParameterError(f"t-max={args.t_max:g}: allowed with gamma={args.gamma:g}: t-max <= "
                             f"{GAMMA_T_MAX / args.gamma:g} (gamma * t-max <= {GAMMA_T_MAX:g}, the solver's steps)")


def _integrate(args, t_eval=None):
    from rayleigh_walker.numerics.studies import rayleigh as ode
    _check_ode_args(args)
    x, y, vx, vy = args.initial
    return ode.integrate(args.gamma, (x, vx, y, vy), args.t_max, t_eval=t_eval, rtol=args.rtol,
                         atol=args.rtol * 1e-2)


def cmd_transient(args) -> int:
    import numpy as np
    if args.csv:
        _check_output_file("--csv", args.csv)
    tr = _integrate(args)
    t = np.linspace(0, args.t_max, args.samples)
    s = tr.sol(t)
    r, v = np.hypot(s[0], s[2]), np.hypot(s[1], s[3])
    E = 0.5 * (r**2 + v**2)
    if args.csv:
        rows = ["t,x,y,vx,vy,r,v,E"] + [",".join(f"{c:.12g}" for c in row)
                                         for row in zip(t, s[0], s[2], s[1], s[3], r, v, E)]
        _atomic_write("--csv", args.csv, "\n".join(rows) + "\n")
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


def cmd_spectrum(args) -> int:
    import numpy as np
    from rayleigh_walker.numerics.studies import identify
    from rayleigh_walker.numerics.methods import spectral
    from rayleigh_walker.theory.machinery.validation import ParameterError
    if not 0 <= args.t_min < args.t_max:
        raise ParameterError(f"t-min={args.t_min:g}: allowed: 0 <= t-min < t-max = {args.t_max:g}")
    if args.t_max - args.t_min > SPECTRUM_WINDOW_MAX:
        raise ParameterError(f"t-max={args.t_max:g}: allowed: t-max - t-min <= {SPECTRUM_WINDOW_MAX:g} "
                             "(the pencil uses at most 2000 samples of the window)")
    dt = 0.05
    n = int(round((args.t_max - args.t_min) / dt)) + 1
    if n < 64:
        raise ParameterError(f"t-max={args.t_max:g}: window too short for a spectrum; allowed: t-max - t-min >= 3.2")
    t = np.linspace(args.t_min, args.t_max, n)
    tr = _integrate(args)
    x = tr.sol(t)[0]
    found = spectral.estimate_tones(t, x)
    ids = identify.identify(found, identify.predicted_tones(args.gamma, args.order))
    if args.json:
        print(json.dumps({"gamma": args.gamma, "window": [args.t_min, args.t_max], "dt": float(t[1] - t[0]),
                          "tones": [i.as_json() for i in ids]}, indent=2))
    else:
        print(f"x(t) tones, Gamma = {args.gamma:g}, window [{args.t_min:g}, {args.t_max:g}]:")
        for i in ids:
            print(f"  f = {i.frequency:.8f} +- {i.frequency_err:.1e}  decay = {i.decay:+.6e} +- {i.decay_err:.1e}  "
                  f"a = {i.amplitude:.3e}  phase = {i.phase:+.4f}  -> {i.identified_as or 'unidentified'}")
    return 0


def cmd_tones(args) -> int:
    from rayleigh_walker.numerics.studies.identify import predicted_tones
    rows = predicted_tones(args.gamma, args.order)
    if args.json:
        print(json.dumps({"gamma": args.gamma, "order": args.order,
                          "tones": [{"frequency": r["frequency"], "decay": r["decay"],
                                     "order": r["order"], "origin": r["origin"]} for r in rows]}, indent=2))
    else:
        print(f"tones of x(t) about the circle, Gamma = {args.gamma:g}, to order {args.order}:")
        for r in rows:
            print(f"  order {r['order']}  {r['origin']:24s} f = {r['frequency']:.8f}  decay = {r['decay']:.6e}")
    return 0


def cmd_orbit(args) -> int:
    from rayleigh_walker.theory.machinery.validation import ParameterError
    for opt, dest, _, models in ORBIT_OPTIONS:
        if getattr(args, dest) is not None and args.model not in models:
            raise ParameterError(f"{opt}={getattr(args, dest):g}: not a parameter of --model {args.model}; allowed "
                                 f"with --model {' or '.join(models)}")
    return ORBIT_STUDIES[args.model](args)


def _orbit_walker(args) -> int:
    """The orbit of the one-bounce model or of its Rayleigh twin (numerics.studies.onebounce), SI options."""
    from rayleigh_walker.numerics.studies import onebounce as N
    names = {opt[2:].replace("-", "_"): field for field, opt, _ in N.FIELDS}       # argparse dest -> field
    base = N.WalkerParameters.paper().as_dict()
    given = {names[k]: getattr(args, k) for k in names if getattr(args, k) is not None}
    p = N.WalkerParameters(**{**base, **given})
    o = N.orbit(p, args.model)
    free = N.free_speed(p, args.model)
    if args.json:
        print(json.dumps({"free_speed": free, "orbits": [o.as_json()]}, indent=2))
        return 0
    print(f"{args.model} orbit: R = {o.radius:.6g} m, Omega = {o.orbital_frequency:.6g} rad/s, "
          f"speed = {o.speed:.6g} m/s, {'stable' if o.stable else 'UNSTABLE'}")
    print(f"  omega = sqrt(kappa/m) = {p.omega:.6g} rad/s, Gamma = {p.Gamma:.6g}, T_V = m/gamma_0 = {p.T_V:.6g} s, "
          f"free speed {p.V_free:.6g} m/s (exact), V_0 = {p.V_0:.6g} m/s (cubic)")
    print(f"  R omega/V_free = {o.radius * p.omega / p.V_free:.6g}; nu = mu_0 T_F/m = {p.nu:.4g}, "
          f"eps = omega T_F = {p.eps:.4g}")
    print("  rightmost roots lambda/Omega (rotating frame): " +
          ", ".join(f"{r.real / o.orbital_frequency:+.6g}{r.imag / o.orbital_frequency:+.6g}i" for r in o.roots))
    return 0


def _orbit_path_memory(args) -> int:
    from rayleigh_walker.numerics.studies import pathmemory as PM
    names = {opt.replace("-", "_"): field for field, opt in PM.OPTION.items()}      # argparse dest -> field
    p = PM.PathMemoryParameters.default(**{names[k]: getattr(args, k) for k in names if getattr(args, k) is not None})
    found = PM.orbits(p, args.max_radius)
    if args.json:
        print(json.dumps({"free_speed": p.free_speed, "orbits": [o.as_json() for o in found]}, indent=2))
        return 0
    r_max = PM.max_radius_of(p, args.max_radius)
    print(f"path-memory, Me = {p.Me:g} (walking threshold Me_W = {p.Me_W:.4g}; beta = {p.beta:.5g}, "
          f"kappa_M = {p.kappa_M:.4g}): free speed {p.free_speed:.6g} m/s; {len(found)} orbit(s) with "
          f"R <= {r_max:.4g} m = {r_max / p.lambda_F:.3g} lambda_F")
    for o in found:
        rm = "none right of -1/(2 T_M)" if o.rightmost is None else f"{o.rightmost.real:+.6g}{o.rightmost.imag:+.6g}i 1/s"
        print(f"  R = {o.radius:.6g} m ({o.radius / p.lambda_F:.4f} lambda_F), Omega = {o.orbital_frequency:.6g} rad/s, "
              f"speed = {o.speed:.6g} m/s, {'stable' if o.stable else 'UNSTABLE'}; rightmost root {rm}")
    return 0


#: the study behind each model of the orbit shortcut (SI options; `analyze` is the one pipeline)
ORBIT_STUDIES = {"rayleigh": _orbit_walker, "one-bounce": _orbit_walker, "path-memory": _orbit_path_memory}


@contextmanager
def _where(args):
    """The executor that --workers/--scheduler ask for, as the default of every map in the command."""
    workers, scheduler = getattr(args, "workers", None), getattr(args, "scheduler", None)
    if workers is None and scheduler is None:
        yield
        return
    from rayleigh_walker.numerics.methods import parallel
    with parallel.executor_for(workers, scheduler) as ex, parallel.using(ex):
        yield


COMMANDS = {"analyze": cmd_analyze, "branches": cmd_branches, "orbit": cmd_orbit, "derive": cmd_derive, "reproduce": cmd_reproduce, "floquet": cmd_floquet, "transient": cmd_transient,
            "spectrum": cmd_spectrum, "tones": cmd_tones, "trajectory": cmd_trajectory, "statistics": cmd_statistics}


def main(argv=None) -> int:
    from rayleigh_walker.theory.machinery.validation import ModelError, ParameterError
    try:
        args = build_parser().parse_args(argv)
        from rayleigh_walker.theory.machinery import codegen
        from rayleigh_walker.derivations.progress import configure
        configure(quiet=args.quiet, force=args.progress)
        if args.no_cache:
            codegen.set_enabled(False)
        with _where(args):
            return COMMANDS[args.command](args)
    except UsageError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    except (ParameterError, ModelError, OSError) as err:
        print(f"rayleigh-walker: error: {err}", file=sys.stderr)
        return 2
    except (ArithmeticError, RuntimeError, ValueError, MemoryError) as err:
        # a failure of the computation itself (solver, overflow, a claim's internal check): one line, status 1
        print(f"rayleigh-walker: failed: {type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''}",
              file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("rayleigh-walker: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
