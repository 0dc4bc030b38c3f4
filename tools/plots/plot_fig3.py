#!/usr/bin/python3
"""Paper Fig. 3 from the CSV of `kite-analyze robust --csv FILE`.

Usage: plot_fig3.py CSV OUT.png

Log-log magnitudes against omega [rad/s]: |S0|, |T0|, 1/|W_p|, 1/|W_m|, the right-hand side of
the sufficient condition (9) (red, as in the paper) and the exact robust performance value of
(8) (black dotted). Uses Debian's python3-matplotlib (run with /usr/bin/python3) and the Agg
backend, so it needs no display.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    title = ""
    rows = []
    with open(path, newline="") as f:
        lines = []
        for line in f:
            if line.startswith("#"):
                title = line[1:].strip()
            else:
                lines.append(line)
    for row in csv.DictReader(lines):
        rows.append({k: float(v) for k, v in row.items()})
    if not rows:
        raise ValueError(f"{path}: no data rows")
    return title, rows


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    try:
        title, rows = read(argv[1])
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_fig3.py: error: {e}", file=sys.stderr)
        return 2
    col = {k: [r[k] for r in rows] for k in rows[0]}
    for needed in ("omega", "S0", "T0", "inv_Wp", "inv_Wm", "rhs9", "exact8"):
        if needed not in col:
            print(f"plot_fig3.py: error: column '{needed}' missing in {argv[1]}", file=sys.stderr)
            return 2
    w = col["omega"]
    fig, ax = plt.subplots(figsize=(9.5, 5.0))
    ax.loglog(w, col["S0"], color="tab:blue", label="$|S_0|$")
    ax.loglog(w, col["T0"], color="tab:green", label="$|T_0|$")
    ax.loglog(w, col["inv_Wp"], color="tab:blue", linestyle="--", label="$1/|W_p|$")
    inv_wm = [v if math.isfinite(v) else float("nan") for v in col["inv_Wm"]]
    ax.loglog(w, inv_wm, color="tab:green", linestyle="--", label="$1/|W_m|$")
    ax.loglog(w, col["rhs9"], color="red", linewidth=1.8, label="RHS of (9), $|W_p\\hat S^p_{t_d}|$")
    ax.loglog(w, col["exact8"], color="black", linestyle=":", linewidth=1.8,
              label="exact $\\sup_\\Delta |W_p S^p_{t_d}|$ (8)")
    ax.axhline(1.0, color="gray", linewidth=0.8)
    ax.set_xlim(max(min(w), 1e-2), min(max(w), 1e2))
    ax.set_ylim(1e-2, 1e1)
    ax.set_xlabel("$\\omega$ [rad/s]")
    ax.set_ylabel("magnitude [-]")
    ax.set_title(title.replace("kite-analyze robust: paper Fig. 3 curves, ", ""), fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
