#!/usr/bin/python3
"""Plot of the envelope study (bench/envelope/envelope.py output), before and after.

    /usr/bin/python3 bench/envelope/plot.py OUT.png RESULT.json[+MORE.json] [RESULT2.json ...]

One column per result file (e.g. before, after); rows: crashes per cell (of the seeds),
lowest elevation over the seeds [rad], median path error RMS [rad]; each panel has mean wind
on x, one line per line length, solid without gusts and dashed with gusts.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, files = sys.argv[1], sys.argv[2:]
    data = []
    for arg in files:  # "a.json+b.json": the cells of both in one column (cells without flights dropped)
        d = None
        for p in arg.split("+"):
            with open(p) as f:
                x = json.load(f)
            x["cells"] = [c for c in x["cells"] if c["flights"] > 0]
            if d is None:
                d = x
            else:
                d["cells"] += x["cells"]
        data.append(d)
    rows = [("crashes", "crashes per cell"), ("min_elevation_rad", "lowest elevation [rad]"),
            ("path_error_rms_median_rad", "path error RMS, median [rad]")]
    fig, axes = plt.subplots(len(rows), len(data), figsize=(5.2 * len(data), 9), squeeze=False,
                             sharex=True)
    lengths = sorted({c["length_m"] for d in data for c in d["cells"]})
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j, d in enumerate(data):
        for i, (key, label) in enumerate(rows):
            ax = axes[i][j]
            for li, L in enumerate(lengths):
                for g in (False, True):
                    cells = sorted((c for c in d["cells"] if c["length_m"] == L and c["gusts"] == g),
                                   key=lambda c: c["wind_mps"])
                    if not cells:
                        continue
                    xs = [c["wind_mps"] for c in cells]
                    ys = [c[key] if c[key] is not None else float("nan") for c in cells]
                    ax.plot(xs, ys, ls="--" if g else "-", marker="o", ms=3,
                            color=colors[li % len(colors)],
                            label=f"{L} m, {'gusts' if g else 'steady'}")
            if key == "min_elevation_rad":
                ax.axhline(0.0, color="k", lw=0.8)
            if key == "path_error_rms_median_rad":
                ax.axhline(0.0175, color="grey", lw=0.8, ls=":")
            if key == "crashes":
                ax.set_ylim(-0.5, max(d["meta"]["seeds"], 1) + 0.5)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if i == 0:
                ax.set_title(d["meta"]["label"])
            if i == len(rows) - 1:
                ax.set_xlabel("mean wind at 60 m [m/s]")
    axes[0][0].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
