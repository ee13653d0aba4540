#!/usr/bin/python3
"""Plots of the reach study (`ehtm reach`): each free coordinate over time
under every controller row beside its minimum-jerk reference, one panel per
coordinate, from the study's folder (reference.csv, table.csv, <row>.csv).

    /usr/bin/python3 scripts/plot_reach.py arm26_reach [OUT.png]

Writes reach.png into that folder unless OUT.png is given.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def columns(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "arm26_reach"
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(folder, "reach.png")
    reference = columns(os.path.join(folder, "reference.csv"))
    with open(os.path.join(folder, "table.csv")) as f:
        rows = [r["controller"] for r in csv.DictReader(f)]
    coordinates = [c[: -len("_deg")] for c in reference if c != "t_s"]
    fig, axes = plt.subplots(1, len(coordinates), figsize=(6 * len(coordinates), 4.5))
    for ax, c in zip(axes, coordinates):
        for row in rows:
            run = columns(os.path.join(folder, row + ".csv"))
            ax.plot(run["t"], run[c + "_deg"], label=row, linewidth=1.2)
        ax.plot(reference["t_s"], reference[c + "_deg"], "k--", label="reference", linewidth=1.5)
        ax.set_title(c)
        ax.set_xlabel("t [s]")
        ax.set_ylabel(c + " [deg]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
