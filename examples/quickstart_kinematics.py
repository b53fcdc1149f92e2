"""Steady no-slip turning and a kinematic path with the paper's vehicle.

Run: python examples/quickstart_kinematics.py  (set ATVSIM_NO_SHOW=1 to skip the window)
"""

import os

import matplotlib.pyplot as plt
import numpy as np

import atvsim

veh = atvsim.preset("paper-fig5")  # Table I with L2H = 0.6 m (reproduces Fig. 5)
print(atvsim.kinematics_table(veh, [0.1, 0.4, 0.8], speed=1.0).to_string(index=False))

res = atvsim.simulate_path(veh, atvsim.Ramp(start=np.pi / 12, stop=np.pi / 4, duration=10.0), 1.0, 50.0)
fig, ax = plt.subplots(layout="constrained")
res.plot(ax=ax, label="T_alpha = 10 s")
print(f"final front CG position: ({res.x1[-1]:.3f}, {res.y1[-1]:.3f}) m, steady R1 = {res.R1[-1]:.3f} m")
if not os.environ.get("ATVSIM_NO_SHOW"):
    plt.show()
