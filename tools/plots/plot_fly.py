#!/usr/bin/python3
"""Paper Fig. 5-8 analogues from a kite-fly run directory (python3 + matplotlib, Agg).

    python3 tools/plots/plot_fly.py RUN_DIR [OUT_DIR]

reads RUN_DIR/timeseries.csv, snapshots.json, paths.csv, identifications.csv and writes
OUT_DIR/fig5-prediction.png, fig6-input-rate.png, fig7-trajectory.png, fig8-parameters.png
(OUT_DIR defaults to RUN_DIR). Angles are plotted in rad, azimuth phi horizontal, elevation
theta vertical (the view from the ground station, as in the paper).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for r in rows:
        for k, v in r.items():
            try:
                cols.setdefault(k, []).append(float(v))
            except ValueError:
                cols.setdefault(k, []).append(v)
    return cols


def fig5(snaps, out):
    n = len(snaps)
    fig, axes = plt.subplots(1, n, figsize=(5 * n, 4.2), squeeze=False)
    for ax, s in zip(axes[0], snaps):
        ref = s["reference"]
        ax.plot([p[1] for p in ref], [p[0] for p in ref], "g-", lw=2, label="reference $\\xi^*$")
        d = s["delay_prediction"]
        ax.plot([p[1] for p in d], [p[0] for p in d], "c.-", label="delay compensation (%.2f s)" % (
            s["delay_steps"] * s["ts"]))
        m = s["mpc_prediction"]
        ax.plot([p[1] for p in m], [p[0] for p in m], "m.-", ms=3,
                label="MPC prediction (%.2f s)" % ((len(m) - 1) * s["ts"]))
        ax.plot(s["xi_est"][1], s["xi_est"][0], "bo", label="estimated position")
        ax.plot(s["xi_true"][1], s["xi_true"][0], "kx", label="true position")
        ax.set_xlabel("azimuth $\\phi$ [rad]")
        ax.set_ylabel("elevation $\\theta$ [rad]")
        ax.set_title("t = %.1f s" % s["t"])
        ax.axis("equal")
        ax.grid(True, alpha=0.3)
    axes[0][0].legend(fontsize=7, loc="best")
    fig.suptitle("Fig. 5 analogue: delay-compensated prediction and MPC prediction")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig6(snaps, out):
    n = len(snaps)
    fig, axes = plt.subplots(1, n, figsize=(5 * n, 3.6), squeeze=False)
    for ax, s in zip(axes[0], snaps):
        rate = s["plan_rate"]
        t = [i * s["ts"] for i in range(len(rate))]
        ax.step(t, rate, "m-", where="post", label="rate of $u^{opt}$")
        ax.axhline(s["l_r"], color="r", ls="--", label="$\\pm l_r$ = %.2f rad/s" % s["l_r"])
        ax.axhline(-s["l_r"], color="r", ls="--")
        ax.set_xlabel("prediction time [s]")
        ax.set_ylabel("$\\dot\\gamma^{cmd}$ [rad/s]")
        ax.set_title("t = %.1f s" % s["t"])
        lim = 1.3 * s["l_r"]
        ax.set_ylim(-lim, lim)
        ax.grid(True, alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Fig. 6 analogue: rate of the optimal input sequence, bounded by $l_r$")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig7(ts, paths, out):
    fig, axes = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [3, 2]})
    ax = axes[0]
    ids = []
    for i in paths["path_id"]:
        if i not in ids:
            ids.append(i)
    cmap = plt.get_cmap("Greens")
    for j, pid in enumerate(ids):
        th = [t for t, p in zip(paths["theta"], paths["path_id"]) if p == pid]
        ph = [f for f, p in zip(paths["phi"], paths["path_id"]) if p == pid]
        ax.plot(ph, th, color=cmap(0.35 + 0.65 * j / max(1, len(ids) - 1)), lw=1.2,
                label="reference paths $\\xi^*$ (light: early)" if j == 0 else None)
    ax.plot(ts["true_phi"], ts["true_theta"], "b-", lw=0.4, alpha=0.7, label="kite (true)")
    ax.set_xlabel("azimuth $\\phi$ [rad]")
    ax.set_ylabel("elevation $\\theta$ [rad]")
    ax.axis("equal")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title("Fig. 7 analogue: trajectory against the varying reference")
    ax2 = axes[1]
    ax2.plot(ts["t"], ts["path_error_rad"], "k-", lw=0.5)
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("path error [rad]")
    ax2.set_title("distance to the nearest reference point")
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def fig8(ts, ident, out):
    fig, axes = plt.subplots(5, 1, figsize=(9, 11), sharex=True)
    t = ts["t"]
    step = max(1, len(t) // 3000)

    def sub(c):
        return c[::step]

    axes[0].plot(sub(t), sub(ts["K_eff_true"]), color="0.7", lw=0.5, label="plant $K_{eff}$ (true)")
    axes[0].plot(sub(t), sub(ts["K"]), "b-", lw=1.5, label="K in use")
    if ident:
        acc = [i for i, a in enumerate(ident["accepted"]) if a == 1]
        axes[0].plot([ident["t"][i] for i in acc], [ident["K_true"][i] for i in acc], "k+",
                     label="mean $K_{eff}$ over the fit window")
    axes[0].set_ylabel("K [rad/(s m)]")
    axes[1].plot(sub(t), sub(ts["t_d_eff_true"]), "k--", lw=1, label="plant $t_{d,eff}$ (true)")
    axes[1].plot(sub(t), [x + 0.1 for x in sub(ts["t_d_eff_true"])], "k:", lw=1,
                 label="$t_{d,eff}$ + 0.1 s (what an eq. 3a fit sees)")
    axes[1].plot(sub(t), sub(ts["t_d"]), "b-", lw=1.5, label="$t_d$ in use")
    axes[1].set_ylabel("$t_d$ [s]")
    axes[2].plot(sub(t), sub(ts["v"]), "b-", lw=1.5, label="v in use")
    axes[2].set_ylabel("$v_{\\theta\\phi}$ [m/s]")
    axes[3].plot(sub(t), sub(ts["true_r"]), "k--", lw=1, label="r (true)")
    axes[3].plot(sub(t), sub(ts["r"]), "b-", lw=1.5, label="r in use")
    axes[3].set_ylabel("r [m]")
    axes[4].plot(sub(t), sub(ts["l_r"]), "r-", lw=1.5, label="$l_r$")
    axes[4].set_ylabel("$l_r$ [rad/s]")
    axes[4].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle("Fig. 8 analogue: identified parameters and the adapted rate limit")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    run = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else run
    os.makedirs(out, exist_ok=True)
    ts = read_csv(os.path.join(run, "timeseries.csv"))
    paths = read_csv(os.path.join(run, "paths.csv"))
    ident_path = os.path.join(run, "identifications.csv")
    ident = read_csv(ident_path) if os.path.getsize(ident_path) > 60 else None
    with open(os.path.join(run, "snapshots.json")) as f:
        snaps = json.load(f)
    if snaps:
        fig5(snaps, os.path.join(out, "fig5-prediction.png"))
        fig6(snaps, os.path.join(out, "fig6-input-rate.png"))
    fig7(ts, paths, os.path.join(out, "fig7-trajectory.png"))
    fig8(ts, ident, os.path.join(out, "fig8-parameters.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
