"""One map for every sweep (numerics.methods.parallel): serial, local processes and a Dask cluster give the same
results bit for bit, in order; a worker that dies costs its tasks a retry, not the sweep."""
import os
import re
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from rayleigh_walker.numerics.studies import floquet as mono
from rayleigh_walker.numerics.methods import parallel

ROOT = Path(__file__).resolve().parents[1]
GAMMAS = [0.3, 1.0, 2.5, 7.0, 25.5, 200.0]     # at 200 a threaded BLAS would round differently (measured)


def _same_sweep(a, b):
    assert np.array_equal(a["gamma"], b["gamma"])
    for m in mono.MODES:
        assert np.array_equal(a["exponents"][m], b["exponents"][m]), m
    assert [r.as_json() for r in a["results"]] == [r.as_json() for r in b["results"]]


def _slow_square(x):
    time.sleep(0.05 * (5 - x))               # the first items finish last
    return x * x


def _fail_on_three(x):
    if x == 3:
        raise ZeroDivisionError("task 3 failed")
    return x


def die_once_then(args):
    """(marker, fn, item): kill the process running it, the first time any process runs it with this marker; then
    fn(item) (fn a module-level function, so that a worker can unpickle it)."""
    marker, fn, item = args
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return fn(item)
    os.close(fd)
    time.sleep(0.2)                          # let the other tasks get going: it dies mid-sweep
    os._exit(17)


def _monodromy_json(g):
    return mono.monodromy(g).as_json()


def _die_once(args):
    """Kill the process running it, the first time any process runs it with this marker; then compute."""
    marker, g = args
    return die_once_then((marker, _monodromy_json, g))


def test_results_come_back_in_order_whatever_order_they_finish_in():
    items = list(range(6))
    with ThreadPoolExecutor(6) as pool:
        assert parallel.map_tasks(_slow_square, items, pool) == [x * x for x in items]
    assert parallel.map_tasks(_slow_square, items, None) == [x * x for x in items]


def test_a_failing_task_raises_its_own_error():
    with pytest.raises(ZeroDivisionError, match="task 3"):
        parallel.map_tasks(_fail_on_three, range(6))
    with pytest.raises(ValueError, match="executor="):
        parallel.map_tasks(_slow_square, [1, 2], executor="threads")


def test_floquet_sweep_local_processes_equal_serial():
    serial = mono.sweep(GAMMAS, executor=None)
    _same_sweep(serial, mono.sweep(GAMMAS))                     # the default local pool
    with ProcessPoolExecutor(2) as pool:
        _same_sweep(serial, mono.sweep(GAMMAS, executor=pool))
    with parallel.using(None):                                   # --workers 1
        _same_sweep(serial, mono.sweep(GAMMAS))


def test_a_local_worker_that_dies_costs_a_retry_not_the_sweep(tmp_path):
    marker = str(tmp_path / "died")
    want = [mono.monodromy(g).as_json() for g in GAMMAS]
    got = parallel.map_tasks(_die_once, [(marker, g) for g in GAMMAS])      # a pool made for the map
    assert os.path.exists(marker) and got == want
    with ProcessPoolExecutor(2) as pool:         # a pool passed in is not ours to replace: its error is raised
        marker2 = str(tmp_path / "died-again")
        with pytest.raises(Exception, match="terminated abruptly|process pool"):
            parallel.map_tasks(_die_once, [(marker2, g) for g in GAMMAS], pool)


def test_no_process_pool_outside_the_one_map():
    """grep: numerics/methods/parallel.py is the only place that makes processes for sweeps."""
    pattern = re.compile(r"multiprocessing|ProcessPoolExecutor|\.Pool\(|os\.fork\(")
    offenders = []
    for folder in ("theory", "numerics", "derivations", "api"):
        for path in (ROOT / folder).rglob("*.py"):
            if path == ROOT / "numerics" / "methods" / "parallel.py":
                continue
            for i, line in enumerate(path.read_text().splitlines(), 1):
                if pattern.search(line):
                    offenders.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not offenders, "\n".join(offenders)


def _inner_executor(_):
    """What executor=DEFAULT means inside a task: None (serial), so that a task never starts a pool."""
    return parallel._resolve(parallel.DEFAULT)


def test_a_task_never_starts_a_pool_of_its_own():
    with ThreadPoolExecutor(2) as ex:
        assert parallel.map_tasks(_inner_executor, [1, 2], ex) == [None, None]
    assert parallel.map_tasks(_inner_executor, [1], None) == [None]
    assert parallel._resolve(parallel.DEFAULT) == parallel.DEFAULT        # outside a task: unchanged


def test_ahead_job_is_started_once_and_collected_once():
    job = parallel.Ahead()
    assert job.start(_slow_square, 2) and not job.start(_slow_square, 3)
    assert job.pending and job.collect() == [4]
    assert not job.pending and job.collect() == []
