#!/usr/bin/env python3
"""The envelope in one table (docs/results.md): mean wind x (gusts, line length).

    python3 bench/envelope/compact.py BEFORE.json[+MORE.json] [AFTER.json[+MORE.json]]

Each cell: crashes/flights, the lowest elevation over the seeds [rad], the median path error
RMS [rad] of the flights that did not crash; with two results "before -> after" per figure.
A cell refused at setup (kite-fly exit 1, no initial path) shows "refused".
"""
import json
import sys


def load(arg):
    cells = {}
    for p in arg.split("+"):
        with open(p) as f:
            d = json.load(f)
        for c in d["cells"]:
            key = (c["wind_mps"], c["gusts"], c["length_m"])
            if c["flights"] > 0 or key not in cells:
                cells[key] = c
    return cells


def fig(c):
    if c is None:
        return "-"
    if c["flights"] == 0:
        return "refused"
    e = c["min_elevation_rad"]
    p = c["path_error_rms_median_rad"]
    return (f"{c['crashes']}/{c['flights']}, {e:.3f}, "
            + (f"{p:.3f}" if p is not None else "-"))


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    res = [load(a) for a in sys.argv[1:3]]
    keys = set().union(*[r.keys() for r in res])
    winds = sorted({k[0] for k in keys})
    cols = sorted({(k[1], k[2]) for k in keys})
    head = " | ".join(f"{'gusts' if g else 'steady'} {L} m" for g, L in cols)
    print(f"| wind [m/s] | {head} |")
    print("|---|" + "---|" * len(cols))
    for w in winds:
        row = []
        for g, L in cols:
            parts = [fig(r.get((w, g, L))) for r in res]
            row.append(" -> ".join(parts))
        print(f"| {w} | " + " | ".join(row) + " |")
    for i, r in enumerate(res):
        n = sum(c["flights"] for c in r.values())
        cr = sum(c["crashes"] for c in r.values())
        ref = sum(c.get("refused", 0) for c in r.values() if c["flights"] == 0)
        print(f"\n{'before' if i == 0 else 'after'}: {cr} crashes in {n} flights"
              + (f", {ref} runs refused at setup" if ref else ""), end="")
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
