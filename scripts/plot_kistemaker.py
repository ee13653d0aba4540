#!/usr/bin/python3
"""Plots of the Kistemaker (2006) study like the paper's Figs. 11 and 12:
elbow angle and angular velocity over time for both arms, alpha, lambda and
the hybrids beside the reference.

    python3 scripts/plot_kistemaker.py results/kistemaker

Writes kistemaker_angle.png and kistemaker_velocity.png into that folder.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ARMS = [("viva_female", "VIVA female arm (optimised)"), ("thums_v3_male", "THUMS v3 male arm (transferred)")]
CONTROLLERS = [("alpha", "alpha", "tab:blue"), ("lambda", "lambda", "tab:green"),
               ("hybrid_kistemaker", "hybrid (Kistemaker)", "tab:red"),
               ("hybrid_standard", "hybrid (standard)", "tab:orange"),
               # tuned and intermittent rows (dashed), where the protocol has them
               ("hybrid_kistemaker_tuned", "hybrid (Kistemaker), tuned", "tab:purple"),
               ("intermittent_lambda", "lambda, intermittent", "tab:olive")]


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in ("t", "angle_deg", "omega_deg_s", "reference_deg")}


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "results/kistemaker"
    for column, label, name in (("angle_deg", "elbow angle [deg]", "kistemaker_angle.png"),
                                ("omega_deg_s", "angular velocity [deg/s]", "kistemaker_velocity.png")):
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
        for ax, (arm, title) in zip(axes, ARMS):
            ref = None
            for controller, legend, colour in CONTROLLERS:
                path = os.path.join(folder, f"{arm}_{controller}.csv")
                if not os.path.exists(path):
                    continue
                data = read(path)
                style = "--" if ("tuned" in controller or "intermittent" in controller) else "-"
                ax.plot(data["t"], data[column], style, color=colour, label=legend, linewidth=1.4)
                ref = data
            if column == "angle_deg":
                ax.plot(ref["t"], ref["reference_deg"], "k:", label="reference (minimum jerk)", linewidth=1.2)
            ax.set_title(title)
            ax.set_xlabel("time [s]")
            ax.grid(alpha=0.3)
        axes[0].set_ylabel(label)
        axes[0].legend(loc="best", fontsize=9)
        fig.tight_layout()
        out = os.path.join(folder, name)
        fig.savefig(out, dpi=120)
        print("wrote", out)


if __name__ == "__main__":
    main()
