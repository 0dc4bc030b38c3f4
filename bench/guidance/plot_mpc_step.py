#!/usr/bin/env python3
"""Paper Fig. 5 and Fig. 6 from one guidance step.

Usage:
  build/bin/kite-analyze mpc --index 300 --dtheta 0.04 --json > step.json
  build/bin/kite-analyze plan --csv path.csv
  bench/guidance/plot_mpc_step.py step.json --path-csv path.csv -o docs/mpc-fig5-fig6.png

Left: reference path (green), current state (blue), delay prediction (cyan), MPC prediction
(magenta) in the (phi, theta) plane. Right: rate of the optimal command sequence with the
bounds +-l_r.
"""
import argparse
import csv
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("step_json")
    ap.add_argument("--path-csv", help="reference points from `kite-analyze plan --csv`")
    ap.add_argument("-o", "--output", default="mpc-fig5-fig6.png")
    a = ap.parse_args()
    with open(a.step_json) as f:
        s = json.load(f)
    ts = s["path"]["ts"]
    lr = s["limits"]["l_r"]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    deg = 180.0 / math.pi
    if a.path_csv:
        th, ph = [], []
        with open(a.path_csv) as f:
            for row in csv.DictReader(f):
                th.append(float(row["theta"]) * deg)
                ph.append(float(row["phi"]) * deg)
        ax1.plot(ph, th, color="green", lw=1, label="reference $\\xi^*$")
    else:
        ref = s["reference"]
        ax1.plot([p[1] * deg for p in ref], [p[0] * deg for p in ref], color="green", lw=1,
                 label="reference $\\xi^*_{l..l+H}$")
    dp = s["delay_prediction"]
    mp = s["mpc_prediction"]
    ax1.plot([s["xi_k"][1] * deg], [s["xi_k"][0] * deg], "o", color="blue", label="state $\\xi_k$")
    ax1.plot([p[1] * deg for p in dp], [p[0] * deg for p in dp], color="cyan", lw=2,
             label="delay prediction (%d steps)" % s["delay_steps"])
    ax1.plot([p[1] * deg for p in mp], [p[0] * deg for p in mp], color="magenta", lw=2,
             label="MPC prediction (H = %d)" % (len(mp) - 1))
    ax1.set_xlabel("azimuth $\\phi$ [deg]")
    ax1.set_ylabel("elevation $\\theta$ [deg]")
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.legend(fontsize=8)
    ax1.set_title("Fig. 5: predicted position trajectory")
    rates = s["gamma_rate"]
    t = [i * ts for i in range(len(rates))]
    ax2.step(t, rates, where="post", color="magenta", label="$\\dot\\gamma^{cmd}$ of $u^{opt}$")
    ax2.axhline(lr, color="k", ls="--", lw=1, label="$\\pm l_r$")
    ax2.axhline(-lr, color="k", ls="--", lw=1)
    ax2.set_xlabel("time in the horizon [s]")
    ax2.set_ylabel("rate [rad/s]")
    ax2.legend(fontsize=8)
    ax2.set_title("Fig. 6: rate of the optimal input sequence")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)


if __name__ == "__main__":
    main()
