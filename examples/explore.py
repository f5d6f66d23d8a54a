# %% [markdown]
# # Exploring the Chaplygin sleigh from Python
#
# `import sleigh` is the project's simulation core: the same numbers as the
# `sleigh` command line, as NumPy arrays. Three pictures: a parameter map, a
# Poincaré section and a trajectory with its held-mass circle.
# (`examples/explore.ipynb` is this file as a notebook.)

# %%
import matplotlib.pyplot as plt
import numpy as np

import sleigh

print(len(sleigh.presets()), "presets, e.g.", sleigh.presets()[14])

# %% [markdown]
# ## A map of net displacement over the blade angle alpha and the offset a
#
# Each cell is one run of fig-3.4.15 to T = 200; `sweep` runs them on every core,
# row-major with the last key fastest.

# %%
n_alpha, n_a = 48, 32
m = sleigh.sweep(
    "fig-3.4.15",
    vary={"alpha": (-3.14, 3.14, n_alpha), "a": (-1.0, 1.0, n_a)},
    observe=["net"],
    t_end=200.0,
)
net = m["net"].reshape(n_alpha, n_a)
alpha = m["params.alpha"].reshape(n_alpha, n_a)[:, 0]
a = m["params.a"].reshape(n_alpha, n_a)[0]
fig, ax = plt.subplots(figsize=(6, 4))
mesh = ax.pcolormesh(alpha, a, net.T, shading="nearest", cmap="viridis")
fig.colorbar(mesh, label="net displacement |P(200) - P(0)|")
ax.set_xlabel("alpha (rad)")
ax.set_ylabel("a")
ax.set_title("fig-3.4.15: net displacement at T = 200")
plt.show()

# %% [markdown]
# ## A Poincaré section
#
# The states where the mass crosses r = 0 going up, in the (p1, p2) plane.

# %%
sec = sleigh.section("fig-3.4.15", surface="r=0", count=400, t_end=4000.0)
fig, ax = plt.subplots(figsize=(5, 4))
ax.plot(sec.p1, sec.p2, ".", markersize=2)
ax.set_xlabel("p1")
ax.set_ylabel("p2")
ax.set_title(f"fig-3.4.15: {sec.rows} crossings of r = 0")
plt.show()

# %% [markdown]
# ## A trajectory with its held-mass circle
#
# fig-4.4.1's mass is driven by the actuator. If it were held where it is at
# t = 20, the sleigh would settle onto the circle the app draws: `held_mass`
# runs ahead with the mass held until the osculating circle stops moving.

# %%
s = sleigh.scenario("fig-4.4.1", t_end=20.0)
tr = sleigh.run(s)
limit = sleigh.held_mass(s, t=20.0)
fig, ax = plt.subplots(figsize=(5, 5))
ax.plot(tr.x, tr.y, label="contact point, t in [0, 20]")
if limit and "circle" in limit:
    (cx, cy), R = limit["circle"]["center"], limit["circle"]["radius"]
    phi = np.linspace(0, 2 * np.pi, 200)
    ax.plot(cx + abs(R) * np.cos(phi), cy + abs(R) * np.sin(phi), "--", label=f"held-mass circle, R = {R:.3f}")
ax.set_aspect("equal")
ax.legend(loc="best")
ax.set_title("fig-4.4.1 and where it goes if the mass is held at t = 20")
plt.show()
print(limit)
