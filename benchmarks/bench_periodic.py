"""Relative periodic orbits (`periodic`, issue 25): one orbit's time on one core, and a 50-point continuation's.

    python benchmarks/bench_periodic.py [--memory ME ...] [--skip-continuation]

Each measurement is one fresh process pinned to one core (os.sched_setaffinity, BLAS on one thread) running
`rayleigh-walker periodic --model path-memory --set Me=ME --start orbit:1 --json` through derivations.cli.main, with
the generated code warm in the cache (a first run of the same command, untimed, warms it). Printed: the wall time
of the command (orbit search, Hopf guess, Newton, multipliers, measures), Newton's iterations, the Bessel orders,
the period, the largest non-trivial |multiplier|, the shape. Target: under 30 s on one core.
Then `periodic ... --set Me=19 --continue Me=18.45:20.5 --points 50` in the same way: its time, the orbits it
converged, the bifurcations it located (no target; the issue asks for the time).
"""
import argparse
import json
import os
import subprocess
import sys

CHILD = r"""
import io, json, os, sys, time, contextlib
os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
from rayleigh_walker.derivations import cli
argv = ["periodic", "--model", "path-memory", "--set", "Me=" + sys.argv[1], "--start", "orbit:1", "--json", "--quiet",
        *sys.argv[2:]]
out = io.StringIO()
t0 = time.perf_counter()
with contextlib.redirect_stdout(out):
    status = cli.main(argv)
seconds = time.perf_counter() - t0
print(json.dumps({"status": status, "seconds": seconds, "result": json.loads(out.getvalue()) if status == 0 else None}))
"""


CONTINUATION = ["--continue", "Me=18.45:20.5", "--points", "50"]


def measure(Me: str, *extra) -> dict:
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    p = subprocess.run([sys.executable, "-c", CHILD, Me, *extra], capture_output=True, text=True, env=env, check=True)
    return json.loads(p.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--memory", nargs="+", default=["19", "20"], help="memories Me (default 19 20)")
    ap.add_argument("--skip-continuation", action="store_true", help="only the single orbits")
    args = ap.parse_args()
    measure(args.memory[0])                                         # warm the cache of generated code
    print(f"{'Me':>6} {'seconds':>8} {'iterations':>10} {'orders':>6} {'period [s]':>12} {'max |rho|':>10}  shape")
    for Me in args.memory:
        m = measure(Me)
        if m["status"] != 0:
            print(f"{Me:>6} {m['seconds']:8.2f}  failed (exit {m['status']})")
            continue
        res = m["result"]
        p = res["family"][0]
        rho = max(complex(r["re"], r["im"]).__abs__() for i, r in enumerate(p["multipliers"]) if i not in p["trivial"])
        note = next(n for n in res["notes"] if n.startswith("Bessel form"))
        orders = note.split()[2]
        iters = p["iterations"]
        print(f"{Me:>6} {m['seconds']:8.2f} {iters:>10} {orders:>6} {p['period']:12.8f} {rho:10.6f}  {p['shape']}")
    print("target: one orbit under 30 s on one core")
    if args.skip_continuation:
        return
    m = measure("19", *CONTINUATION)
    if m["status"] != 0:
        print(f"continuation {' '.join(CONTINUATION)}: failed (exit {m['status']}) after {m['seconds']:.1f} s")
        return
    res = m["result"]
    fam = res["family"]
    print(f"continuation from Me = 19, {' '.join(CONTINUATION)}: {m['seconds']:.1f} s, {len(fam)} orbits, Me "
          f"{min(e['value'] for e in fam):.6g} to {max(e['value'] for e in fam):.6g}, "
          f"{sum(e['stable'] for e in fam)} stable")
    for b in res["bifurcations"]:
        print(f"  {b['kind']} at Me = {b['value']:.8g}" + (f", multiplier {b['multiplier']['re']:+.6f}"
                                                         f"{b['multiplier']['im']:+.6f}i" if b["multiplier"] else ""))
    for n in res["notes"]:
        if n.startswith("towards"):
            print("  " + n)


if __name__ == "__main__":
    main()
