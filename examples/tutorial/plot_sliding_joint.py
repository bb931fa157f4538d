#!/usr/bin/python3
"""Tutorial chapter 3 figure from tutorial_sliding_joint's joint.csv.

  plot_sliding_joint.py JOINT.csv FIGURE_DIR

writes FIGURE_DIR/sliding_joint.png: the joint's material station s against the
rigid kinematics x_r1(phi0), their difference, and the constraint errors at the
position, velocity and acceleration levels.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    rows = list(csv.DictReader(open(argv[1])))
    c = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    t = c["time_s"] * 1e3
    os.makedirs(argv[2], exist_ok=True)
    fig, ax = plt.subplots(3, 1, figsize=(6, 6.4), sharex=True)
    ax[0].plot(t, c["x_r1_m"] * 1e3, "k-", lw=2.5, alpha=0.4, label="rigid x_r1(phi0)")
    ax[0].plot(t, c["station_m"] * 1e3, "C0-", lw=1, label="joint station s (flexible rod)")
    ax[0].set_ylabel("mm from A")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, (c["station_m"] - c["x_r1_m"]) * 1e9, "C1-")
    ax[1].set_ylabel("s - x_r1 [nm]")
    for key, label in (("max_position_error", "position [m]"), ("max_velocity_error", "velocity [m/s]"),
                       ("max_acceleration_error", "acceleration [m/s^2]")):
        ax[2].semilogy(t, np.maximum(np.abs(c[key]), 1e-18), label=label)
    ax[2].set_ylabel("largest constraint error")
    ax[2].set_xlabel("time [ms]")
    ax[2].legend(fontsize=8)
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle("Uncoupled quick-return mechanism: the sliding joint")
    fig.tight_layout()
    fig.savefig(os.path.join(argv[2], "sliding_joint.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv)
