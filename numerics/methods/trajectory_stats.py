"""Statistics of trajectories of a memory model: histograms of the radius and of the angular momentum per unit mass
L = x v_y - y v_x, their means, their means over sliding windows of a few memory times and the joint distribution
of those (Perrard et al., Nature Commun. 5, 3219 (2014) find clusters labelled by two integers), and the mean wave
field from the mode amplitudes (numerics.methods.modes). numpy histograms; model units.
"""
from __future__ import annotations

import math

import numpy as np

from rayleigh_walker.theory.machinery.validation import ParameterError, finite_real

WINDOW = 3.0                       # memory times a sliding window spans


def statistics(runs, skip: float = 0.0, bins: int = 60, labels=None) -> dict:
    """Of runs [(arrays {t, x, y, vx, vy[, amplitude_t, amplitudes]}, meta)]: histograms of r and L = x v_y - y v_x
    over every run (after t >= skip), their means, the means over sliding windows of WINDOW memory times
    (meta["memory_time"]; half-overlapping) with their joint histogram, and the mean wave field where the runs
    kept mode amplitudes (meta["wave"]: k)."""
    skip = finite_real("skip", skip)
    labels = labels or [f"run {i}" for i in range(len(runs))]
    rs, Ls, wr, wL, memory = [], [], [], [], set()
    amp_sum, amp_n, wave, extent = None, 0, None, 0.0
    for path, (a, meta) in zip(labels, runs):
        if "amplitudes" in a and meta.get("wave"):
            sel = a["amplitude_t"] >= skip
            if wave is None or meta["wave"] == wave and a["amplitudes"].shape[1] == amp_sum.size:
                wave = meta["wave"]
                amp_sum = (0 if amp_sum is None else amp_sum) + a["amplitudes"][sel].sum(axis=0)
                amp_n += int(sel.sum())
                extent = max(extent, 1.1 * float(np.max(np.hypot(a["x"], a["y"]))))
        keep = a["t"] >= skip
        if keep.sum() < 2:
            raise ParameterError(f"skip={skip!r}: leaves fewer than 2 samples of {path!r} (t-max {a['t'][-1]:.6g})")
        t = a["t"][keep]
        r = np.hypot(a["x"][keep], a["y"][keep])
        L = a["x"][keep] * a["vy"][keep] - a["y"][keep] * a["vx"][keep]
        rs.append(r)
        Ls.append(L)
        Tm = float(meta.get("memory_time", 0.0))
        memory.add(Tm)
        dt = t[1] - t[0]
        w = max(2, int(round(WINDOW * Tm / dt))) if Tm > 0 else max(2, t.size // 20)
        for i in range(0, t.size - w + 1, max(1, w // 2)):
            wr.append(float(np.mean(r[i:i + w])))
            wL.append(float(np.mean(L[i:i + w])))
    r, L = np.concatenate(rs), np.concatenate(Ls)
    hr, er = np.histogram(r, bins=bins)
    hL, eL = np.histogram(L, bins=bins)
    out = {"samples": int(r.size), "skip": skip, "mean_radius": float(np.mean(r)),
           "mean_angular_momentum": float(np.mean(L)),
           "radius_histogram": {"edges": er.tolist(), "counts": hr.tolist()},
           "angular_momentum_histogram": {"edges": eL.tolist(), "counts": hL.tolist()},
           "window_memory_times": WINDOW, "memory_times": sorted(memory),
           "windows": {"mean_radius": wr, "mean_angular_momentum": wL}}
    if amp_n:
        out["mean_wave_field"] = mean_field(amp_sum / amp_n, wave["k"], extent)
    if len(wr) >= 2:
        h2, xe, ye = np.histogram2d(wr, wL, bins=min(40, max(2, len(wr) // 4)))
        out["joint_window_histogram"] = {"radius_edges": xe.tolist(), "angular_momentum_edges": ye.tolist(),
                                         "counts": h2.astype(int).tolist()}
    return out


def mean_field(amps, k: float, extent: float, n: int = 161) -> dict:
    """phi(x) = (1/N) sum_j (C_j cos + S_j sin)(k e_j . x) of the mean amplitudes on an n x n grid over [-extent,
    extent]^2 (numerics.methods.modes: c grad phi is the mean memory force)."""
    N = amps.size // 2
    th = np.arange(N) * math.pi / N
    g = np.linspace(-extent, extent, n)
    X, Y = np.meshgrid(g, g)
    ph = k * (X[..., None] * np.cos(th) + Y[..., None] * np.sin(th))
    phi = (np.cos(ph) @ amps[:N] + np.sin(ph) @ amps[N:]) / N
    return {"extent": extent, "grid": g.tolist(), "phi": phi.tolist(),
            "note": "phi = (1/N) sum_j (C_j cos + S_j sin)(k e_j . x), time-averaged; c grad phi is the mean force"}
