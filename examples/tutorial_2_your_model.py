# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Tutorial 2: your own model through `analyze`
#
# A walker in a well that stiffens with the radius, x'' = -x (1 + c r^2) + Gamma x' (1 - v^2): the
# paper's Rayleigh oscillator (Eq. (3)) with an anharmonic well. The file `my_model.py` beside this one
# defines it as a `PlanarModel`; `analyze` does the rest. Open this file as a notebook with jupytext, or
# run it as a script.

# %%
import json
import os

from rayleigh_walker import analyze, load_model, models

here = os.path.dirname(os.path.abspath(__file__)) if "__file__" in globals() else os.getcwd()
model = load_model(os.path.join(here, "my_model.py"))
model

# %% [markdown]
# The whole analysis at Gamma = 2, c = 1/2: equivariance (proved), both senses of rotation, the
# characteristic roots of the co-rotating linearisation (the rotation root 0 among them), stability,
# a monodromy of the inertial A(t) as the check, and the tones of x(t) to order 3.

# %%
result = analyze(model, Gamma=2, c=0.5)
print(result.summary())

# %% [markdown]
# The orbit in numbers, as a script would read it, and the equations as LaTeX.

# %%
orbit = result.as_json()["orbits"][0]
print(json.dumps({k: orbit[k] for k in ("sense", "radius", "speed", "orbital_frequency", "stable")}, indent=1))
for d in result.equations:
    if d.label == "corotating-characteristic":
        print(d.latex())

# %% [markdown]
# With c = 0 (the file's default) the model is the paper's own: the same roots as the built-in `rayleigh`
# model.

# %%
mine = analyze(model, Gamma=2).orbits[0].stability.roots
paper = analyze(models.get("rayleigh"), Gamma=2).orbits[0].stability.roots
print(max(abs(a - b) for a, b in zip(mine, paper)))
assert max(abs(a - b) for a, b in zip(mine, paper)) < 1e-12

# %% [markdown]
# How the stiffening of the well moves the roots: the characteristic roots s of the co-rotating linearisation
# (the paper's mu = s + i) at Gamma = 2 as c grows. The rotation root stays at 0; the others are the orbit's
# decay rates and frequencies in the co-rotating frame.

# %%
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(6, 4))
for c, colour in zip((0.0, 0.25, 0.5, 1.0), ("C0", "C1", "C2", "C3")):
    given = {"c": c} if c else {}                  # c is declared positive; its default 0 is the paper's model
    roots = analyze(model, Gamma=2, **given).orbits[0].stability.roots
    ax.plot([complex(s).real for s in roots], [complex(s).imag for s in roots], "o", color=colour, label=f"c = {c:g}")
ax.axvline(0, color="gray", lw=0.5)
ax.set_xlabel("Re s")
ax.set_ylabel("Im s")
ax.set_title("anharmonic-rayleigh at Gamma = 2: roots of the co-rotating linearisation")
ax.legend()
plt.show()
