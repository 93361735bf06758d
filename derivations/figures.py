"""Figures of the report. Each entry of FIGURES writes one PNG into the given folder."""
from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402

from rayleigh_walker.numerics import monodromy as mono  # noqa: E402
from rayleigh_walker.theory import energy, floquet, propulsion  # noqa: E402
from rayleigh_walker.theory import symbols as S  # noqa: E402

FIGURES = {}


def figure(name):
    def deco(fn):
        FIGURES[name] = fn
        return fn
    return deco


def _save(fig, folder, name):
    path = os.path.join(folder, name)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


@figure("fig5a_energy_balance.png")
def fig5a(folder, **_):
    """dE/dt against v^2 (Fig. 5(a)), from the derived balance."""
    w = np.linspace(0, 1.6, 300)
    f = energy.lambdified_balance()
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for g in (0.5, 1.0, 2.0):
        ax.plot(w, f(np.sqrt(w), g), label=f"Gamma = {g}")
    ax.axhline(0, color="k", lw=0.5)
    for p in energy.fixed_points():
        ax.plot(float(p["v"]) ** 2, 0, "o" if p["stable"] else "s", mfc="k" if p["stable"] else "w", mec="k")
    ax.set_xlabel("v^2")
    ax.set_ylabel("dE/dt")
    ax.set_title("Energy balance dE/dt = Gamma v^2 (1 - v^2)")
    ax.legend()
    return _save(fig, folder, "fig5a_energy_balance.png")


@figure("appendix_truncation_error.png")
def fig_truncation(folder, **_):
    """Relative error of the cubic V_0 against the exact free speed, as a function of z = k_F V T_F."""
    err, series = propulsion.truncation_error()
    f = sp.lambdify(S.z, err, modules=["scipy", "numpy"])
    fs = sp.lambdify(S.z, series, modules="numpy")
    z = np.linspace(0.02, 3.5, 300)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(z, f(z), label="exact: V_0(cubic)/V(exact) - 1")
    ax.plot(z, fs(z), "--", label=f"series {sp.sstr(series)}")
    z0 = 2 * np.pi / 4.75e-3 * 10e-3 * 0.025
    ax.axvline(z0, color="gray", lw=0.8)
    ax.text(z0, ax.get_ylim()[0] * 0.9, " paper's k_F V_0 T_F", fontsize=8)
    ax.set_xlabel("z = k_F V T_F")
    ax.set_ylabel("relative error")
    ax.set_title("Cubic truncation of the one-bounce force")
    ax.legend(fontsize=8)
    return _save(fig, folder, "appendix_truncation_error.png")


def _floquet_sweep(progress=None):
    g_num = np.logspace(-3, 3, 31)
    g_ex = np.logspace(-3, 3, 400)
    num = mono.sweep(g_num, progress=progress)
    ex = floquet.lambdified_exponents()(g_ex)
    return g_num, num["exponents"], g_ex, {m: mono.wrap_mu(v) for m, v in ex.items()}


@figure("fig6cd_floquet_exponents.png")
def fig6cd(folder, progress=None, **_):
    """Fig. 6(c,d): Re and Im of the four exponents against Gamma: monodromy points over exact curves."""
    g_num, num, g_ex, ex = _floquet_sweep(progress)
    colors = {"fast": "k", "neutral": "g", "slow+": "b", "slow-": "c"}
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    fig.subplots_adjust(wspace=0.3)
    for m in floquet.MODES:
        a.plot(g_ex, ex[m].real, color=colors[m], lw=1)
        a.plot(g_num, num[m].real, "o", mfc="none", color=colors[m], label=m)
        b.plot(g_ex, ex[m].imag, color=colors[m], lw=1)
        b.plot(g_num, num[m].imag, "o", mfc="none", color=colors[m], label=m)
    a.set_xscale("log")
    a.set_yscale("symlog", linthresh=1e-3)
    a.set_xlabel("Gamma")
    a.set_ylabel("Re mu")
    a.set_title("(c) Re mu: monodromy (o) over exact roots (-)")
    b.set_xscale("log")
    b.set_xlabel("Gamma")
    b.set_ylabel("Im mu  (in (-1, 1])")
    b.axhline(np.sqrt(2) - 1, ls=":", color="gray")
    b.axhline(1 - np.sqrt(2), ls=":", color="gray")
    b.set_title("(d) Im mu; dotted: paper's +-(sqrt 2 - 1)")
    a.legend(fontsize=8)
    return _save(fig, folder, "fig6cd_floquet_exponents.png")


@figure("linear_convergence_rate.png")
def fig_rate(folder, **_):
    """Slowest non-neutral linear decay rate (as T_R/T_c = 2 pi b) against Gamma, Gamma_m marked."""
    g = np.logspace(-2, 2, 400)
    ex = floquet.lambdified_exponents()(g)
    b = np.min([-ex[m].real for m in ("fast", "slow+", "slow-")], axis=0)
    rate = floquet.convergence_rate()
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(g, 2 * np.pi * b)
    ax.axvline(float(rate["Gamma_m"]), color="r", ls="--", label=f"linear Gamma_m = {float(rate['Gamma_m']):.3f}")
    ax.axvline(1.75, color="gray", ls=":", label="paper Gamma_m = 1.75")
    ax.set_xscale("log")
    ax.set_xlabel("Gamma")
    ax.set_ylabel("T_R/T_c = 2 pi x slowest rate")
    ax.legend(fontsize=8)
    return _save(fig, folder, "linear_convergence_rate.png")
