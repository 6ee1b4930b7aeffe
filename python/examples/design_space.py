"""Design-space walk-through, as a notebook would do it: one mission's IP map, then the AD and
PFD maps over (T~0, L~'0), with the mission marked. Run:

    python python/examples/design_space.py [OUT_DIR]

and look at OUT_DIR/ip_map.png and OUT_DIR/design_space.png (default OUT_DIR: ./runs/python-example).
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no display needed
import matplotlib.pyplot as plt
import numpy as np

import tetherdyn as td

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "runs/python-example")
out.mkdir(parents=True, exist_ok=True)

# Table 2.1, row 5 of the dissertation, with its constants: published AD 68.65 %, PFD 18.41 %.
mission = td.Mission(
    tension="75mN", mass="17.5kg", speed="4m/s", altitude="1200km", length="2.85km",
    constants="mantri2007",
)
m = td.map(mission)
print(mission)
print(f"AD {m.ad:.2f} %  PFD {m.pfd:.2f} %  (published 68.65 %, 18.41 %)")
for label, share in zip(td.BAND_LABELS, m.bands):
    print(f"  {label:<10} {share:6.2f} %")

fig, ax = plt.subplots(figsize=(6, 5))
im = ax.pcolormesh(m.phi_deg, m.theta_deg, 100 * m.final_length, shading="nearest", cmap="viridis")
fig.colorbar(im, label="final length L/Lf (%)")
ax.set(xlabel="phi0 (deg)", ylabel="theta0 (deg)", title=f"IP map: AD {m.ad:.1f} %, PFD {m.pfd:.1f} %")
fig.savefig(out / "ip_map.png", dpi=120, bbox_inches="tight")

# The design space: AD and PFD over a log grid of (T~0, L~'0) (coarse here: 25 x 25 points,
# IPs every 10 degrees; `points=101, ip_step=5` gives the dissertation's Figs. 2.14-2.15).
g = td.grid(log=True, points=25, ip_step=10)
print(g)
fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
for ax, values, name in ((axes[0], g.ad, "AD"), (axes[1], g.pfd, "PFD")):
    im = ax.pcolormesh(g.nd_speed, g.nd_tension, values, shading="nearest", cmap="magma", vmin=0, vmax=100)
    ax.contour(g.nd_speed, g.nd_tension, values, levels=[50, 75, 90], colors="white", linewidths=0.8)
    ax.plot(mission.nd_speed, mission.nd_tension, "c*", markersize=14, label="Table 2.1 row 5")
    ax.set(xscale="log", yscale="log", xlabel="L~'0 = L'0 / (Omega Lf)", title=f"{name} (%)")
    fig.colorbar(im, ax=ax)
axes[0].set_ylabel("T~0 = T0 / (mbar Lf Omega^2)")
axes[0].legend(loc="lower left")
fig.savefig(out / "design_space.png", dpi=120, bbox_inches="tight")
best = np.unravel_index(np.argmax(g.pfd), g.pfd.shape)
print(f"highest PFD {g.pfd[best]:.2f} % at T~0 = {g.nd_tension[best[0]]:.3g}, L~'0 = {g.nd_speed[best[1]]:.3g}")
print(f"wrote {out / 'ip_map.png'} and {out / 'design_space.png'}")
