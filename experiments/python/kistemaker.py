#!/usr/bin/python3
"""The Kistemaker et al. (2006) study from Python: the table and both figures
(the paper's Figs. 11 and 12) in a page of code, on the same library as
`ehtm kistemaker`.

    /usr/bin/python3 experiments/python/kistemaker.py [OUT_DIR]

Writes kistemaker_angle.png and kistemaker_velocity.png into OUT_DIR (default
results/python_kistemaker), which also caches the equilibria.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ehtm  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "results/python_kistemaker"
os.makedirs(out, exist_ok=True)
female = ehtm.Arm.from_file("models/viva_female_arm.json")
male = ehtm.Arm.from_file("models/thums_v3_male_arm.json")
study = ehtm.kistemaker("experiments/kistemaker2006/protocol.json", female, male, out_dir=out)
print(study.to_pandas()[["arm", "controller", "mse_deg2", "paper_mse_deg2"]].to_string(index=False))

for column, label in (("angle_deg", "elbow angle [deg]"), ("omega_deg_s", "angular velocity [deg/s]")):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, arm in zip(axes, ("viva_female", "thums_v3_male")):
        for controller in ("alpha", "lambda", "hybrid_kistemaker", "hybrid_standard"):
            run = study.runs[f"{arm}_{controller}"]
            ax.plot(run.t, run[column], label=controller, linewidth=1.4)
        if column == "angle_deg":
            ax.plot(run.t, run["reference_deg"], "k--", label="reference", linewidth=1.2)
        ax.set_title(arm)
        ax.set_xlabel("time [s]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(label)
    axes[0].legend(fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"kistemaker_{column.split('_')[0]}.png"), dpi=120)
print("figures in", out)
