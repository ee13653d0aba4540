#!/usr/bin/python3
"""Sweeps the speed gain kd_s of Kistemaker's hybrid controller over a few
values and plots its MSE against the reference, on both arms (the source arm
optimised once, the target arm transferred with each gain).

    /usr/bin/python3 experiments/python/kd_sweep.py [OUT_DIR]
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ehtm  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "results/python_kd_sweep"
os.makedirs(out, exist_ok=True)
with open("experiments/kistemaker2006/protocol.json") as f:
    protocol = json.load(f)
protocol["controllers"] = ["hybrid_kistemaker"]
female = ehtm.Arm.from_file("models/viva_female_arm.json")
male = ehtm.Arm.from_file("models/thums_v3_male_arm.json")

gains = [0.25, 0.5, 1.0, 2.0, 4.0]
mse = {"viva_female": [], "thums_v3_male": []}
for kd in gains:
    protocol["kd_s"] = kd
    # A folder per gain: the source equilibria do not depend on kd_s, the transfer does.
    study = ehtm.kistemaker(protocol, female, male, out_dir=os.path.join(out, f"kd_{kd:g}"))
    for r in study.records:
        mse[r["arm"]].append(r["mse_deg2"])
    print(f"kd_s = {kd:5.2f} s: " + ", ".join(f"{a} {v[-1]:.2f} deg^2" for a, v in mse.items()))

fig, ax = plt.subplots(figsize=(6, 4))
for arm, values in mse.items():
    ax.plot(gains, values, "o-", label=arm)
ax.set_xscale("log")
ax.set_xlabel("kd_s [s]")
ax.set_ylabel("MSE against the reference [deg^2]")
ax.set_title("Kistemaker's hybrid: MSE against the speed gain")
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "kd_sweep.png"), dpi=120)
print("wrote", os.path.join(out, "kd_sweep.png"))
