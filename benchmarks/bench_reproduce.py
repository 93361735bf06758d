"""Wall time of a whole `rayleigh-walker reproduce` (fresh process, into a temporary folder).

    python benchmarks/bench_reproduce.py [--runs 1]
"""
import argparse
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=1)
    n = ap.parse_args().runs
    times = []
    for _ in range(n):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "rayleigh_walker.derivations.cli", "reproduce", "--out",
                            f"{d}/report", "--quiet"], check=True, stdout=subprocess.DEVNULL)
            times.append(time.perf_counter() - t0)
    print(f"rayleigh-walker reproduce ({n} run(s)): median {statistics.median(times):.1f} s "
          f"(target < 150 s on 2 cores)")


if __name__ == "__main__":
    main()
