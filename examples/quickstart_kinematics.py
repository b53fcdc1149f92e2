"""Steady no-slip turning and a kinematic path with the paper's vehicle.

Run: python examples/quickstart_kinematics.py  (writes quickstart_kinematics.png; no display needed)
"""

import numpy as np

import atvsim
from atvsim.plot import new_figure, save_png

veh = atvsim.preset("paper-fig5")  # Table I with L2H = 0.6 m (reproduces Fig. 5)
print(atvsim.kinematics_table(veh, [0.1, 0.4, 0.8], speed=1.0).to_string(index=False))

res = atvsim.simulate_path(veh, atvsim.Ramp(start=np.pi / 12, stop=np.pi / 4, duration=10.0), 1.0, 50.0)
fig, ax = new_figure()
res.plot(ax=ax, label="T_alpha = 10 s")
print(f"final front CG position: ({res.x1[-1]:.3f}, {res.y1[-1]:.3f}) m, steady R1 = {res.R1[-1]:.3f} m")
ax.set_title("Kinematic path: alpha from pi/12 to pi/4 in 10 s, 1 m/s", fontsize="medium")
save_png(fig, "quickstart_kinematics.png")
print("wrote quickstart_kinematics.png")
