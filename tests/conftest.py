import os
import shutil

# small matrices only: threaded BLAS adds contention on 2 cores (set before numpy is imported)
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest
from threadpoolctl import threadpool_limits

# and where a plugin imported numpy first, its loaded BLAS held to one thread all the same (the serial reference
# of a sweep must round as the sweep's tasks do: numerics.methods.parallel)
_ONE_THREAD = threadpool_limits(limits=1)

HAS_PDFLATEX = shutil.which("pdflatex") is not None
needs_pdflatex = pytest.mark.skipif(not HAS_PDFLATEX and not os.environ.get("CI"),
                                    reason="pdflatex not installed (CI installs it)")


@pytest.fixture(scope="session")
def report_dir(tmp_path_factory):
    """One full `reproduce` run (a subprocess, as a user runs it), shared by the report, verdict and
    findings tests. Returns (folder, completed process). Into a temporary folder, or where
    RAYLEIGH_WALKER_TEST_REPORT_OUT names one that does not exist yet (CI: report/, which `make docs` then builds
    the site from instead of running reproduce again)."""
    import subprocess
    import sys
    from pathlib import Path
    given = os.environ.get("RAYLEIGH_WALKER_TEST_REPORT_OUT")
    out = Path(given).resolve() if given and not Path(given).exists() else tmp_path_factory.mktemp("report") / "rep"
    res = subprocess.run([sys.executable, "-m", "rayleigh_walker.derivations.cli", "reproduce", "--out", str(out),
                          "--quiet"], capture_output=True, text=True, timeout=1200)
    return out, res


@pytest.fixture(scope="session")
def report_json(report_dir):
    import json
    out, res = report_dir
    assert res.returncode == 0, res.stderr
    return json.loads((out / "report.json").read_text())
