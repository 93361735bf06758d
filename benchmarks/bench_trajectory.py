"""Trajectories of the path memory at high memory: the mode form (DOP853 on 4 + 2N states) against the history
integrator (RK4 with the stored past), cost per orbital period and accuracy on the exact orbit.

    python benchmarks/bench_trajectory.py [--memories 10 40 100 1000] [--periods 5]

Per Me (the stated drop of theory/models/builtin/path_memory.py, started on its smallest orbit with its exact
past): the directions N chosen for max-radius 3 lambda_F, the integrator's own time per orbital period, and
max |r/R - 1| over the run (the orbit is exact, so this is the integrator's error plus any growth of an unstable
orbit from round-off); the history integrator at its default step beside it, up to Me = 100 (its cost grows with
the memory). One process, generated code warm.
"""
import argparse
import math
import time

import numpy as np

from rayleigh_walker.numerics.methods.modes import ModeSystem
from rayleigh_walker.numerics.studies import pathmemory as PM
from rayleigh_walker.theory.compiled import builtin


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--memories", type=float, nargs="+", default=[10.0, 40.0, 100.0, 1000.0])
    ap.add_argument("--periods", type=float, default=5.0)
    ap.add_argument("--history-max", type=float, default=100.0, help="largest Me for the history integrator")
    args = ap.parse_args()
    cm = builtin("path-memory")
    print(f"{'Me':>6s} {'N':>4s} {'modes s/period':>15s} {'steps/period':>13s} {'max|r/R-1|':>11s} "
          f"{'history s/period':>17s} {'max|r/R-1|':>11s}")
    for Me in args.memories:
        p = PM.PathMemoryParameters.default(Me=Me)
        o = PM.orbits(p, max_radius=1.5 * p.lambda_F, stability=False)[0]
        T = 2 * math.pi / o.orbital_frequency
        ms = ModeSystem(cm, cm.values(Me=Me), 3 * p.lambda_F)
        s0 = ms.on_orbit(o.radius, o.speed, 1)
        tr = ms.run(s0, args.periods * T, rtol=1e-10, samples=int(50 * args.periods))
        dev = float(np.max(np.abs(np.hypot(*tr.states[:2]) / o.radius - 1)))
        per = tr.meta["integration_seconds"] / args.periods
        hist = "-", "-"
        if Me <= args.history_max:
            t0 = time.perf_counter()
            th = PM.integrate(p, PM.on_orbit(o), T, step=PM.default_step(p, T))
            hist = f"{time.perf_counter() - t0:17.2f}", f"{float(np.max(np.abs(th.r / o.radius - 1))):11.1e}"
        print(f"{Me:6g} {ms.N:4d} {per:15.3f} {tr.meta['steps'] / args.periods:13.0f} {dev:11.1e} "
              f"{hist[0]:>17s} {hist[1]:>11s}")


if __name__ == "__main__":
    main()
