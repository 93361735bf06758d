"""One map for every sweep: a task over many parameters, on any `concurrent.futures.Executor`.

    map_tasks(fn, items, executor=DEFAULT, progress=None) -> [fn(item) for item in items]

* executor=DEFAULT: the executor set by `using` (the CLI's --workers/--scheduler), else a local process
  pool sized to the machine (`os.cpu_count()`), made for the call;
  None: serially, in this process; an Executor: used as it is and not shut down, e.g. a Dask
  `distributed.Client(address).get_executor()` for a cluster (`executor_for(scheduler=...)`).
* Results come back in the order of `items`, whatever the order they finish in, and equal the serial
  ones bit for bit: the same code on the same numbers, and every task, serial or not, runs with its BLAS
  limited to one thread (threadpoolctl). A threaded BLAS rounds differently from a single-threaded one
  (last bits of a monodromy at Gamma ~ 200, measured), and a Dask worker runs single-threaded anyway.
* A failing task raises its exception here, after the other tasks are cancelled. A worker that dies
  costs its tasks a retry, not the sweep: on Dask the scheduler runs them again on another worker (up to
  its `distributed.scheduler.allowed-failures`); a local pool made here is replaced by a fresh one and
  the unfinished tasks are submitted again (up to `RETRIES` times). An executor passed in that breaks is
  not ours to replace: its error is raised.
* progress(done, total) is called as tasks finish (a tqdm bar's update, derivations.progress).
* A task never starts a pool of its own: inside a task, executor=DEFAULT means serial (a map of a map runs
  its inner map where the outer task runs).

`start_map` is the same without waiting: it returns a handle whose `result()` collects the results in
order later. `ahead(fn, item)` runs one task on a second core (or on the executor `using` set) while this
process goes on: reproduce computes the one-bounce sweeps and the independent derivations that way;
`Ahead` keeps one such job, started once and collected once.
fn and the items must be picklable for a process pool or a cluster: a module-level function and plain data.
"""
from __future__ import annotations

import concurrent.futures as cf
import contextvars
import os
from contextlib import contextmanager

from rayleigh_walker.theory.machinery.validation import ParameterError

DEFAULT = "default"
RETRIES = 2                      # fresh local pools after a worker died, per map
_UNSET = object()
#: the executor that DEFAULT means here, where one is set (`using`; None: serial); a context variable, so that
#: tasks running in threads of one process (a thread pool, a Dask worker's threads) each have their own
_CURRENT = contextvars.ContextVar("rayleigh_walker_executor", default=_UNSET)


class _Task:
    """fn(item) with BLAS limited to one thread: the same rounding in this process, a local pool or Dask.
    (The matrices here are 4x4 to a few hundred: a second BLAS thread only adds contention.)"""

    def __init__(self, fn):
        self.fn = fn

    def __call__(self, item):
        with one_blas_thread(), using(None):
            return self.fn(item)


@contextmanager
def one_blas_thread():
    """Within the block, numpy's and scipy's BLAS run on one thread (threadpoolctl), as every task does."""
    import numpy  # noqa: F401  (numpy's and scipy's BLAS loaded first: a limit reaches only loaded ones)
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits
    with threadpool_limits(limits=1):
        yield


class _Serial:
    """Runs each task when its result is asked for (executor=None): the same handle, no process."""

    def __init__(self, fn, items):
        self.fn, self.items = _Task(fn), list(items)

    def result(self, progress=None):
        out = []
        for i, item in enumerate(self.items):
            out.append(self.fn(item))
            if progress:
                progress(i + 1, len(self.items))
        return out

    def cancel(self):
        pass


class MapHandle:
    """Futures of a started map; `result()` returns their results in the order of the items."""

    def __init__(self, fn, items, executor, workers: int | None = None):
        self.fn, self.items = _Task(fn), items
        self.executor = executor
        self.workers = workers      # set: a local pool of that size made for this map (shut down when done,
        self.owned = workers is not None    # replaced when a process of it died)
        self.futures = [executor.submit(self.fn, item) for item in items]

    def result(self, progress=None):
        out = [None] * len(self.items)
        pending = dict(enumerate(self.futures))
        done, retries = 0, 0
        try:
            while pending:
                index = {f: i for i, f in pending.items()}
                broken = False
                for f in cf.as_completed(list(index)):
                    try:
                        value = f.result()
                    except cf.BrokenExecutor:
                        if not self.owned or retries >= RETRIES:
                            raise
                        broken = True
                        break
                    i = index[f]
                    out[i] = value
                    del pending[i]
                    done += 1
                    if progress:
                        progress(done, len(self.items))
                if broken:          # a process of our pool died: a fresh pool runs what had not finished
                    retries += 1
                    self.executor.shutdown(wait=False, cancel_futures=True)
                    self.executor = default_executor(self.workers)
                    pending = {i: self.executor.submit(self.fn, self.items[i]) for i in pending}
            return out
        except BaseException:
            self.cancel()
            raise
        finally:
            self._close()

    def cancel(self):
        for f in self.futures:
            f.cancel()
        self._close(wait=False)

    def _close(self, wait=True):
        if self.owned and self.executor is not None:
            self.executor.shutdown(wait=wait, cancel_futures=not wait)
            self.executor = None


def default_executor(max_workers: int | None = None) -> cf.Executor:
    """A local process pool sized to the machine. Its processes are started by 'forkserver' where the
    platform has it (Linux; Python 3.14's default there), else 'spawn': never forked from this process,
    which may hold threads (a Dask client, a progress bar) that a fork would copy mid-flight. Each
    worker pays its imports once (~0.5 s with a warm cache). As with any such pool, a script that starts
    one needs `if __name__ == "__main__":`."""
    import multiprocessing as mp
    method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
    return cf.ProcessPoolExecutor(max_workers=max_workers or os.cpu_count() or 1, mp_context=mp.get_context(method))


def _resolve(executor):
    """DEFAULT -> the executor `using` set (None: serial), or DEFAULT itself where none is set."""
    if isinstance(executor, str):
        if executor != DEFAULT:
            raise ValueError(f"executor={executor!r}: allowed: None, {DEFAULT!r} or a concurrent.futures.Executor")
        current = _CURRENT.get()
        return executor if current is _UNSET else current
    if executor is not None and not hasattr(executor, "submit"):
        raise ValueError(f"executor={executor!r}: allowed: None, {DEFAULT!r} or a concurrent.futures.Executor")
    return executor


def start_map(fn, items, executor=DEFAULT):
    """Submit fn(item) for every item; returns a handle (see the module docstring)."""
    items = list(items)
    ex = _resolve(executor)
    if ex is None or len(items) == 0 or (isinstance(ex, str) and len(items) == 1):
        return _Serial(fn, items)
    if isinstance(ex, str):
        n = min(len(items), os.cpu_count() or 1)
        return MapHandle(fn, items, default_executor(n), workers=n)
    return MapHandle(fn, items, ex)


def ahead(fn, item, executor=DEFAULT):
    """Start fn(item) now, beside this process, and return a handle; `handle.result()[0]` is fn(item).

    executor=DEFAULT: the executor `using` set, else one more local process where the machine has a
    second core, else (one core) serially when the result is asked for; None: serially then; an
    Executor: that one."""
    ex = _resolve(executor)
    if ex is None or (isinstance(ex, str) and (os.cpu_count() or 1) < 2):
        return _Serial(fn, [item])
    if not isinstance(ex, str):
        return MapHandle(fn, [item], ex)
    try:
        return MapHandle(fn, [item], default_executor(1), workers=1)
    except OSError:             # no processes to be had here: the same work, later, in this process
        return _Serial(fn, [item])


def ahead_executor(executor=DEFAULT):
    """(executor, owned) for several jobs computed ahead one after another, each collected on its own as soon as it
    is done (`Ahead.start(..., executor)`): the executor `using` set; else, where the machine has a second core, a
    local pool of one process (owned: the caller shuts it down), whose jobs run in the order they were started
    instead of sharing the second core; else None (each serially, when its result is asked for)."""
    ex = _resolve(executor)
    if ex is None or not isinstance(ex, str):
        return ex, False
    if (os.cpu_count() or 1) < 2:
        return None, False
    try:
        return default_executor(1), True
    except OSError:             # no processes to be had here: the same work, later, in this process
        return None, False


class Ahead:
    """One job computed ahead (`ahead`): `start` it once, `collect` its result once, or `cancel` it."""

    def __init__(self):
        self._pending: list = []

    @property
    def pending(self) -> bool:
        return bool(self._pending)

    def start(self, fn, item, executor=DEFAULT) -> bool:
        """Start fn(item) beside this process (`ahead`, on `executor`); False (nothing started) when a job is
        already pending."""
        if self._pending:
            return False
        self._pending.append(ahead(fn, item, executor))
        return True

    def collect(self) -> list:
        """[fn(item)] of the pending job, waiting for it; [] when none is pending."""
        out = [h.result()[0] for h in self._pending]
        self._pending.clear()
        return out

    def cancel(self) -> None:
        while self._pending:
            self._pending.pop().cancel()


def map_tasks(fn, items, executor=DEFAULT, progress=None) -> list:
    """[fn(item) for item in items] on the executor, in order (see the module docstring)."""
    return start_map(fn, items, executor).result(progress)


@contextmanager
def using(executor):
    """Within the block, executor=DEFAULT means `executor` (the CLI sets its --workers/--scheduler choice so)."""
    token = _CURRENT.set(executor)
    try:
        yield executor
    finally:
        _CURRENT.reset(token)


@contextmanager
def executor_for(workers: int | None = None, scheduler: str | None = None):
    """The executor the CLI's --workers N / --scheduler ADDRESS ask for: a Dask cluster's (distributed
    installed: `pip install rayleigh-walker[distributed]`), N local processes, serial for N = 1, or the
    default local pool."""
    if scheduler:
        try:
            from distributed import Client
        except ImportError:
            raise ParameterError(f"--scheduler={scheduler!r}: Dask's distributed is not installed; allowed with "
                                 "pip install 'rayleigh-walker[distributed]'") from None
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, ValueError, TypeError) as err:
            first = str(err).splitlines()[0] if str(err) else type(err).__name__
            raise ParameterError(f"--scheduler={scheduler!r}: cannot connect ({first}); allowed: the address of a "
                                 "running Dask scheduler, e.g. tcp://HOST:8786 (start one with: dask scheduler)") from None
        try:
            yield client.get_executor()
        finally:
            client.close()
        return
    if workers == 1:
        yield None
        return
    pool = default_executor(workers)
    try:
        yield pool
    finally:
        pool.shutdown()
