#!/usr/bin/python3
"""Plots a kite-sim-check trace: the flown figure-eights in the (phi, theta) plane coloured
by time, and r, K_eff, t_d_eff and the line force over time.
   /usr/bin/python3 common/sim/demo/plot_sim_check.py trace.csv out.png  (Debian matplotlib)"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    col = {k: [float(r[k]) for r in rows] for k in rows[0]}
    fig, ax = plt.subplots(2, 2, figsize=(11, 7))
    sc = ax[0, 0].scatter(col["phi_rad"], col["theta_rad"], c=col["t_s"], s=1, cmap="viridis")
    fig.colorbar(sc, ax=ax[0, 0], label="t [s]")
    ax[0, 0].set_xlabel("phi [rad]")
    ax[0, 0].set_ylabel("theta [rad]")
    ax[0, 0].set_title("flown path (test pilot)")
    ax[0, 0].invert_xaxis()  # as seen from the ground station: +phi to the left
    ax[0, 1].plot(col["t_s"], col["r_m"])
    ax[0, 1].set_ylabel("r [m]")
    ax[0, 1].set_title("line length (winch law)")
    ax[1, 0].plot(col["t_s"], col["K_eff"], lw=0.5, label="K_eff [rad/(s m)]")
    ax[1, 0].plot(col["t_s"], col["t_d_eff_s"], label="t_d_eff [s]")
    ax[1, 0].legend()
    ax[1, 0].set_xlabel("t [s]")
    ax[1, 1].plot(col["t_s"], [f / 1000 for f in col["force_n"]], lw=0.5)
    ax[1, 1].set_ylabel("line force [kN]")
    ax[1, 1].set_xlabel("t [s]")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=90)


if __name__ == "__main__":
    main()
