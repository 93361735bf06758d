# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Tutorial 1: the paper in ten minutes
#
# Labousse & Perrard reduce a walking droplet in a harmonic well to a two-dimensional Rayleigh oscillator. This
# tutorial runs the toolkit's three moves on it: **derive** an equation of the paper with SymPy from its premises,
# **check** it against independent numerics through generated code, and **read the ledger**, where each
# quantitative claim of the paper gets the toolkit's value and a verdict.
#
# Units: those of the paper's Eq. (3), time in 1/omega and lengths in V_0/omega.

# %%
from rayleigh_walker.theory import registry

model = {d.label: d for d in registry.derive("model")}
model["rayleigh-dimensionless"]

# %% [markdown]
# That is the paper's Eq. (3), derived from the dimensional Eq. (2) by scaling time with 1/omega and lengths
# with V_0/omega. Every result keeps its provenance: the premise, each named step, and the comparison with the
# paper's printed form.

# %%
print(model["rayleigh-dimensionless"].render_steps())

# %% [markdown]
# ## Derive: the Floquet exponents
#
# Linearised about the circular orbit r = 1, the perturbations obey Eqs. (5) with the pi-periodic matrix A(t) of
# Eq. (6). In the frame co-rotating with the orbit the linearisation is autonomous: its characteristic polynomial
# gives every Floquet exponent, mu = lambda + i.

# %%
floquet = {d.label: d for d in registry.derive("floquet")}
floquet["characteristic-polynomial"]

# %% [markdown]
# ## Check: the exponents against a monodromy matrix
#
# The independent check integrates dU/dt = A(t) U over one period pi (the generated A(t), scipy's DOP853 in a
# structured, log-scale form so that the fast multiplier does not underflow) and takes mu = log(rho)/pi.

# %%
from rayleigh_walker.numerics.studies import floquet as F

for gamma in (0.5, 25.5):
    exact, mono = F.exact_result(gamma), F.monodromy(gamma)
    for mode in F.modes():
        a, b = exact.exponents[mode], mono.exponents[mode]
        print(f"Gamma = {gamma:5}  {mode:8s} exact {a.real:+.12f}{a.imag:+.12f}i   "
              f"monodromy {b.real:+.12f}{b.imag:+.12f}i   |diff| = {abs(a - b):.1e}")

# %% [markdown]
# Across Gamma, as in the paper's Fig. 6(c): the real parts of the four exponents (exact, lines) and of the
# monodromy's (points). The fast one goes as -2 Gamma, the neutral one stays at 0 (the rotation), and the slow
# pair is damped fastest near Gamma_m.

# %%
import matplotlib.pyplot as plt
import numpy as np

gammas = np.geomspace(0.05, 50.0, 40)
exact = F.sweep(gammas, method="exact", executor=None)["exponents"]
sampled = gammas[::6]
mono = F.sweep(sampled, executor=None)["exponents"]
fig, ax = plt.subplots(figsize=(6, 4))
for mode, colour in zip(F.modes(), ("C0", "C1", "C2", "C3")):
    ax.semilogx(gammas, np.real(exact[mode]), color=colour, label=mode)
    ax.semilogx(sampled, np.real(mono[mode]), "o", color=colour, mfc="none")
ax.set_ylim(-3, 0.3)
ax.set_xlabel(r"$\Gamma$")
ax.set_ylabel(r"$\mathrm{Re}\,\mu$")
ax.set_title("Floquet exponents: exact (lines) and monodromy (circles)")
ax.legend()
plt.show()

# %% [markdown]
# ## Read the ledger
#
# A claim of the paper is an entry of the ledger (`derivations/ledger/`); `evaluate` runs it and applies the one
# verdict policy. Here, the paper's statement that the convergence to the orbit is fastest at Gamma_m = 1.75:

# %%
from rayleigh_walker.derivations import ledger
from rayleigh_walker.derivations.ledger.claims import evaluate

claims = ledger.load()
row = evaluate(claims["gamma-m-linear"])
print(row["paper"])
print("paper:", row["paper_value"], " toolkit:", round(row["toolkit_value"], 6), " verdict:", row["verdict"])
print(row["summary"])

# %% [markdown]
# The toolkit's value, derived from the characteristic polynomial and checked by the monodromy's slowest rate, is
# not the paper's: a finding, reported with its numbers (the summary above). Fits of transients, the paper's own
# method, are the separate claim `gamma-m-transient`. `make reproduce` runs every claim and writes the whole report; the
# [ledger](../generated/ledger) and the [findings](../generated/findings) of this site are generated from it.

# %%
print(f"{len(claims)} claims in the ledger:", ", ".join(sorted(claims)))
