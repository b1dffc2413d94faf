# %% [markdown]
# # Figure 5 of the paper from Python
#
# The passenger's peak responses against speed, 3 to 50 m/s by 0.1, from one call to
# `fullcar.sweep` (the batched kernel, all cores), drawn with matplotlib. Run it as a script
# (`python python/examples/figure5.py`, which writes `figure5.png`) or cell by cell in Jupyter.

# %%
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import fullcar

car = fullcar.Car()  # Table 1, h = 0.5 m
speeds = np.round(np.arange(3.0, 50.0 + 1e-9, 0.1), 1)
df = fullcar.sweep(car, "speed", speeds, outputs=["peaks"])
df.head()

# %%
panels = [
    ("max_abs_r_dz", 1000.0, "(a) peak passenger vertical displacement", "mm"),
    ("max_abs_r_dy", 1000.0, "(b) peak passenger lateral displacement", "mm"),
    ("max_abs_r_dz_ddot", 1.0, "(c) peak passenger vertical acceleration", "m/s²"),
    ("max_abs_r_dy_ddot", 1.0, "(d) peak passenger lateral acceleration", "m/s²"),
]
fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
for ax, (column, scale, title, unit) in zip(axes.flat, panels):
    ax.plot(df["speed"], df[column] * scale)
    if unit == "m/s²":
        ax.axhline(0.49, color="k", ls="--", lw=0.8, label="ISO 2631 level quoted by the paper")
        ax.legend(loc="upper right")
    ax.set(title=title, xlabel="v (m/s)", ylabel=f"{column} ({unit})")
    ax.grid(alpha=0.3)
fig.suptitle("Figure 5: peak responses of the passenger against speed")
fig.savefig("figure5.png", dpi=110)
print(f"{len(df)} speeds; the seat's vertical acceleration peaks at "
      f"{df.loc[df.max_abs_r_dz_ddot.idxmax(), 'speed']} m/s; figure5.png written")
