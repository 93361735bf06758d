"""`rayleigh-walker branches`: branches of circular orbits against one parameter, with their stability."""
from __future__ import annotations

import argparse

from rayleigh_walker.derivations.commands.common import (figure_then_json, model_options, set_option, sweep_inputs,
                                                         varied, vary_text)

NAME = "branches"
SWEEP = True

BRANCHES_HELP = """Branches of circular orbits against one parameter, with their stability.

At N values of the varied parameter (LO and HI included, linearly spaced) every orbit is found and its
stability decided as by `analyze` (without the tone expansion and the monodromy check), and the orbits of
neighbouring values are joined into branches by continuity in radius. Each point is stable, unstable (a
real root right of the imaginary axis) or oscillatory (unstable through a complex pair: the orbit wobbles;
its radius oscillates at radial_frequency = |Im s|, frequency_ratio = |Im s|/Omega, the same for an orbit and
its mirror image; the frequencies of x(t) in the model's frame are Omega +- |Im s|). The values run as
tasks of one map (--workers, --scheduler); the result does not depend on where they ran.

units: the model's own; sense +1 counter-clockwise; roots s of the co-rotating linearisation.
output (--json): {"model", "vary": {"name", "lo", "hi", "n"}, "parameters", "values",
  "branches": [{"sense", "points": [{"value", "radius", "orbital_frequency", "stable", "kind",
  "rightmost_root": {"re", "im"}, "radial_frequency", "frequency_ratio",
  "inertial_frequencies": {"orbital_plus_radial", "orbital_minus_radial"}}]}]}.
--plot FILE: radius against the parameter; stable solid, unstable dashed, oscillatory dotted.
"""


def add_parser(sub):
    b = sub.add_parser("branches", help="branches of orbits against one parameter, with their stability",
                       formatter_class=argparse.RawDescriptionHelpFormatter, description=BRANCHES_HELP)
    model_options(b)
    b.add_argument("--vary", required=True, metavar="NAME=LO:HI:N",
                   help="the parameter varied, from LO to HI (LO < HI) at N values, 2 <= N <= 10^4")
    set_option(b, "another parameter's value (repeat for several); the rest keep the model's defaults")
    b.add_argument("--max-radius", type=float, metavar="R",
                   help="a memory model: the largest orbit radius sought, > 0 (default: the model's search radius)")
    b.add_argument("--json", action="store_true", help="print JSON (see above)")
    b.add_argument("--plot", metavar="FILE", help="write the figure (PNG)")
    return b


def run(args) -> int:
    from rayleigh_walker.derivations import branches as BR
    from rayleigh_walker.derivations.progress import counter
    given, source, cm = sweep_inputs(args)
    vary = varied(args.vary, cm, given)
    cm.values(**given)
    with counter("branches", vary[3], "value") as tick:
        res = BR.branches(source, vary, given, args.max_radius, progress=tick)
    if figure_then_json(args, res, lambda tmp: BR.plot(res, tmp, cm.units)):
        return 0
    v = res["vary"]
    print(f"{res['model']}: {len(res['branches'])} branch(es) over {vary_text(res)}")
    for br in res["branches"]:
        pts = br["points"]
        kinds = sorted({p["kind"] for p in pts})
        print(f"  sense {br['sense']:+d}: {len(pts)} points, {v['name']} {pts[0]['value']:.6g} to "
              f"{pts[-1]['value']:.6g}, radius {pts[0]['radius']:.6g} to {pts[-1]['radius']:.6g}; {', '.join(kinds)}")
    return 0
