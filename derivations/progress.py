"""Progress of long work on stderr, with tqdm: what is running, how far it is, and the time left.

Shown when stderr is a terminal. `--quiet` silences it; `--progress` shows it even when stderr is not a
terminal (a log file, a batch job). stdout is never written here, so JSON on stdout stays clean.

    configure(quiet=..., force=...)          # the CLI, once
    with stages(["claim a", "claim b"], "reproduce") as step:
        step("claim a"); ...                 # one stage done per call after the first; the bar names the running one
    with counter("floquet", n) as tick:      # a sweep: tick(done, total) is numerics.methods.parallel's progress
        map_tasks(fn, items, progress=tick)
"""
from __future__ import annotations

import sys
from contextlib import contextmanager

_MODE = ["auto"]          # "auto": when stderr is a terminal; "on"; "off"


def configure(quiet: bool = False, force: bool = False) -> None:
    _MODE[0] = "off" if quiet else ("on" if force else "auto")


def enabled() -> bool:
    if _MODE[0] == "auto":
        return bool(getattr(sys.stderr, "isatty", lambda: False)())
    return _MODE[0] == "on"


def _bar(desc: str, total: int, unit: str):
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True, leave=True,
                mininterval=0.5, bar_format="{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt} "
                                            "[{elapsed}<{remaining}] {postfix}")


@contextmanager
def stages(names, desc: str):
    """A bar over named stages; `step(name)` marks the previous stage done and shows `name` as running.
    Yields a no-op where progress is off."""
    names = list(names)
    if not enabled() or not names:
        yield lambda name: None
        return
    bar = _bar(desc, len(names), "stage")
    started = [False]

    def step(name: str) -> None:
        if started[0]:
            bar.update(1)
        started[0] = True
        bar.set_postfix_str(name, refresh=True)
    try:
        yield step
        if started[0]:
            bar.update(1)
    finally:
        bar.close()


@contextmanager
def counter(desc: str, total: int, unit: str = "task"):
    """A bar for a sweep; yields `tick(done, total)` (the progress callback of numerics.methods.parallel.map_tasks
    and the sweeps), or None where progress is off."""
    if not enabled() or total < 1:
        yield None
        return
    bar = _bar(desc, total, unit)

    def tick(done: int, total_: int) -> None:
        bar.update(done - bar.n)
    try:
        yield tick
    finally:
        bar.close()
