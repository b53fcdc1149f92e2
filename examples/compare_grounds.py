"""The Fig. 7 ramp with slip: kinematic path vs dynamics on firm and on soft ground.

Run: python examples/compare_grounds.py  (writes compare_grounds.png; no display needed)
"""

import numpy as np

import atvsim
from atvsim import Model, PrescribedSteer, SpeedHold, load_terrain, simulate
from atvsim.plot import legend_outside, new_figure, save_png

veh = atvsim.preset("paper-fig5")
ramp = atvsim.Ramp(start=np.pi / 12, stop=np.pi / 4, duration=10.0)
fig, ax = new_figure(figsize=(8.0, 5.0))
atvsim.simulate_path(veh, ramp, 1.0, 50.0).plot(ax=ax, label="kinematic (no slip)", rear=False)
for name in ("firm", "soft"):
    model = Model(veh, load_terrain(name), SpeedHold(speed=1.0), PrescribedSteer(alpha=ramp))
    res = simulate(model, 50.0, method="ros4")
    ax.plot(res["x1_m"], res["y1_m"], label=f"dynamic, {name} ground")
    print(f"{name}: steady R1 = {res['R1_m'][-1]:.3f} m, D1 = {res['D1_m'][-1]:.3f} m, "
          f"M = {res['M_Nm'][-1]:.2f} N m, min load margin = {res['load_margin'].min():.3f}")
ax.set_title("Fig. 7 ramp (T_alpha = 10 s) at 1 m/s: kinematic path vs dynamics", fontsize="medium")
legend_outside(ax)
save_png(fig, "compare_grounds.png")
print("wrote compare_grounds.png")
