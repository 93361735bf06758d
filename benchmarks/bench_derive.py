"""Cold `rayleigh-walker derive`: a fresh process each run; prints the median wall time.

    python benchmarks/bench_derive.py [--runs 5]
"""
import argparse
import statistics
import subprocess
import sys
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    n = ap.parse_args().runs
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "rayleigh_walker.derivations.cli", "derive", "--json"],
                       check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    print(f"rayleigh-walker derive (cold, {n} runs): median {statistics.median(times):.2f} s, "
          f"min {min(times):.2f} s, max {max(times):.2f} s  (target < 10 s on 2 cores)")


if __name__ == "__main__":
    main()
