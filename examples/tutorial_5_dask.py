# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Tutorial 5: a sweep on a Dask cluster
#
# Every sweep of the toolkit goes through one map (`numerics.methods.parallel.map_tasks`) and takes an
# `executor=`: `None` runs serially, the default is a local process pool, and any `concurrent.futures.Executor`
# will do, Dask's among them. Here a `distributed.LocalCluster` of two worker processes stands in for a real
# cluster; on one, start `dask scheduler` and `dask worker tcp://HOST:8786` and pass
# `distributed.Client("tcp://HOST:8786").get_executor()` instead (or `--scheduler tcp://HOST:8786` to the CLI).
#
# Install the extra first: `pip install 'rayleigh-walker[distributed]'`.

# %%
import dask
import distributed
import numpy as np

from rayleigh_walker.numerics.studies import floquet as F

gammas = np.geomspace(0.1, 100.0, 16)
# worker processes by fork: run as a script, this file has no `if __name__ == "__main__"` guard, which Dask's
# default (spawn) would need
dask.config.set({"distributed.worker.multiprocessing-method": "fork"})
cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                   silence_logs=40)
client = distributed.Client(cluster)
on_dask = F.sweep(gammas, executor=client.get_executor())
serial = F.sweep(gammas, executor=None)

# %% [markdown]
# The result is the same bit for bit wherever the tasks ran: every task holds BLAS to one thread, so that a serial
# run, local processes and Dask round alike.

# %%
same = all(np.array_equal(on_dask["exponents"][m], serial["exponents"][m]) for m in serial["exponents"])
print("workers:", len(client.scheduler_info()["workers"]), " equal to the serial sweep, bit for bit:", same)

# %% [markdown]
# The slow pair's exponent against Gamma: the decay rate -Re mu of the slowest mode (the convergence to the
# orbit) peaks at Gamma_m = 3 sqrt(2)/4, the paper's Fig. 4.

# %%
import matplotlib.pyplot as plt

slow = np.asarray(on_dask["exponents"]["slow+"])
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.semilogx(gammas, -slow.real, "o-")
ax.axvline(3 * np.sqrt(2) / 4, color="gray", ls=":", label=r"$\Gamma_m = 3\sqrt{2}/4$")
ax.set_xlabel(r"$\Gamma$")
ax.set_ylabel(r"$-\mathrm{Re}\,\mu_{s+}$")
ax.legend()
plt.show()

# %%
client.close()
cluster.close()
