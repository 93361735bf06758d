# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Tutorial 4: trajectories at high memory and their statistics
#
# At high memory a drop in a well does not settle on one orbit: it wanders between them, and the experiments
# (Perrard et al., Nature Commun. 5, 3219, 2014) read the statistics of long walks, clusters of the mean radius and
# angular momentum. Integrating the path memory with its whole stored past costs more the longer the memory. For
# its kernel the toolkit derives an exact reduction: J_0 is a superposition of plane waves, so the wave field is
# a sum of N plane-wave modes whose amplitudes obey linear ODEs driven by the drop. The integro-differential
# equation becomes an ODE of 4 + 2N states, advanced by an adaptive, error-controlled integrator (diffrax under
# JAX where the `fast` extra is installed, else scipy's DOP853); N is chosen from a derived error bound for the
# disc the drop may visit.

# %%
from rayleigh_walker.theory.compiled import builtin

cm = builtin("path-memory")
info = cm.wave_modes()
print("mode form applies:", info["applies"])
print("\n".join(info["steps"].splitlines()[:12]))

# %% [markdown]
# ## A long walk at Me = 100
#
# From the first orbit of `analyze`'s list, with its exact past, kicked by 1% in radius; 500 s of model time (SI
# units: m, s), the drop kept inside 0.04 m. `run` returns the arrays and the meta that `trajectory --out` writes.

# %%
from rayleigh_walker.derivations import trajectories as TR

arrays, meta = TR.run(cm, {"Me": 100.0}, 500.0, start="orbit:1", kick=0.01, max_radius=0.04)
print({k: meta[k] for k in ("method", "integrator", "directions", "states", "rtol", "integration_seconds")})
print(f"the orbit started from: R = {1e3 * meta['orbit']['radius']:.3f} mm; memory time {meta['memory_time']} s")

# %%
import matplotlib.pyplot as plt
import numpy as np

fig, ax = plt.subplots(figsize=(5, 5))
ax.plot(1e3 * arrays["x"], 1e3 * arrays["y"], lw=0.3)
ax.set_aspect("equal")
ax.set_xlabel("x (mm)")
ax.set_ylabel("y (mm)")
ax.set_title("path memory, Me = 100: 500 s")
plt.show()

# %% [markdown]
# ## Statistics
#
# The histograms of the radius and of the angular momentum per unit mass L = x v_y - y v_x, their means over
# sliding windows of 3 memory times and the joint distribution of those window means, and the mean wave field
# (`rayleigh-walker statistics FILE.npz --plot stats.png` does the same from files). The first 50 s are skipped.

# %%
from rayleigh_walker.numerics.methods.trajectory_stats import statistics

stats = statistics([(arrays, meta)], skip=50.0)
print(f"mean radius {1e3 * stats['mean_radius']:.3f} mm, mean angular momentum "
      f"{1e6 * stats['mean_angular_momentum']:.4f} mm^2/s, {len(stats['windows']['mean_radius'])} windows")
TR.plot_statistics({"files": ["tutorial"], **stats}, "tutorial_4_statistics.png")

# %% [markdown]
# ![statistics](tutorial_4_statistics.png)
#
# ## The independent reference
#
# The history integrator (RK4 at a fixed step with the stored past) needs no reduction; it is the reference of
# the modes, and the method for a kernel without a mode form (`trajectory` picks it by itself and says why). Over
# half a second from the same kicked start the two agree to the history integrator's error: its stored past holds
# the kicked point at t = 0, a jump that its quadrature weighs at first order in the step. Its cost per step grows
# with the memory; that of the modes does not.

# %%
orbit = tuple(meta["orbit"][k] for k in ("sense", "radius", "speed"))
short = {m: TR.run(cm, {"Me": 100.0}, 0.5, start="orbit:1", kick=0.01, max_radius=0.04, method=m, orbit=orbit,
                   samples_per_second=50, backend="scipy")
         for m in ("modes", "history")}
(a, ma), (b, mb) = short["modes"], short["history"]
gap = max(np.max(np.abs(a[k] - b[k])) for k in ("x", "y"))
print(f"modes {ma['integration_seconds']:.2f} s, history {mb['integration_seconds']:.2f} s; largest gap in "
      f"position {gap:.2e} m, {gap / orbit[1]:.1e} of the radius")
