#!/usr/bin/python3
"""Plots of the isometric test (like the paper's Fig. 15) and the stretch
reflex (like Fig. 14).

    /usr/bin/python3 scripts/plot_stability.py results/isometric results/reflex
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    iso, reflex = (sys.argv[1:3] + ["results/isometric", "results/reflex"][len(sys.argv[1:3]):])
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for name, label, colour in (("ehtm", "EHTM (four elements)", "tab:red"),
                                ("hill3", "three-element Hill", "tab:blue")):
        d = read(os.path.join(iso, f"isometric_{name}.csv"))
        axes[0].plot(d["t"], d["reaction_torque_N_m"], color=colour, label=label)
        tail = [(t, x) for t, x in zip(d["t"], d["reaction_torque_N_m"]) if t >= 0.7]
        axes[1].plot([t for t, _ in tail], [x for _, x in tail], color=colour, label=label)
    axes[0].set_title("joint reaction torque, extensor STIM ramp 0.3-0.7 s")
    axes[1].set_title("after the ramp (zoom)")
    for ax in axes:
        ax.set_xlabel("time [s]")
        ax.set_ylabel("reaction torque [N m]")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(iso, "isometric.png"), dpi=120)
    print("wrote", os.path.join(iso, "isometric.png"))

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for name, label, colour in (("passive", "passive", "k"), ("omega_5pct", "omega 5 %", "tab:blue"),
                                ("omega_3pct", "omega 3 %", "tab:green"),
                                ("omega_2pct", "omega 2 %", "tab:red")):
        d = read(os.path.join(reflex, f"reflex_{name}.csv"))
        axes[0].plot(d["t"], d["angle_deg"], color=colour, label=label)
        axes[1].plot(d["t"], d["BRAC_q"], color=colour, label=label)
    axes[0].set_ylabel("elbow angle [deg]")
    axes[1].set_ylabel("brachialis activity q [-]")
    axes[0].set_title("forearm released from its support")
    axes[1].set_title("flexor activation (brachialis)")
    for ax in axes:
        ax.set_xlabel("time [s]")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(reflex, "reflex.png"), dpi=120)
    print("wrote", os.path.join(reflex, "reflex.png"))


if __name__ == "__main__":
    main()
