#!/usr/bin/env python3
"""Where the path error comes from (issue 15, item 3), from kite-fly's time series.

    python3 bench/envelope/path_error_budget.py RUN_DIR [RUN_DIR ...] [--json OUT]

RUN_DIR is a kite-fly --out directory (timeseries.csv and prediction.csv). Over the cycles
from t >= 10 s (kite-fly's evaluation start) in NORMAL steering mode, RMS [rad] of:

  path        the path error (timeseries path_error_rad: TRUE position to the nearest point
              of the reference in force; kite-fly's path_error_rms_rad)
  estimation  great circle |xi_est(k) - xi_true(k)|: the estimator's position error
  prediction  great circle |xi_hat_{k+d}(made at k) - xi_true(k+d)|: the delay prediction's
              error over d steps (section 3.1: model (3) with the identified K, t_d, v, r and
              the past commands), estimation error included
  mpc_start   ref_distance: |xi_hat_{k+d} - xi*_l|, how far the MPC's own start point is from
              its reference point: the error the MPC sees and plans to remove over its
              horizon H (what is left of it is the tracking/plan part)
  heading     wrap(gamma_true(k) - gamma_cmd(k - d)): the heading loop's error (Smith
              predictor + plant) against the command delayed by the dead time d
  smith       wrap(gamma_hat(k) - gamma_true(k + d)): the Smith predictor's heading prediction

and the path error split by where the kite is: |phi| >= 0.35 rad (the turns of the eight) and
|phi| < 0.35 rad (the crossing), each with its share of the squared error.
"""
import argparse
import csv
import json
import math
import statistics
import sys


def gc(t1, p1, t2, p2):
    c = math.sin(t1) * math.sin(t2) + math.cos(t1) * math.cos(t2) * math.cos(p1 - p2)
    return math.acos(max(-1.0, min(1.0, c)))


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def rms(v):
    return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")


def budget(run):
    with open(f"{run}/timeseries.csv", newline="") as f:
        ts = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    with open(f"{run}/prediction.csv", newline="") as f:
        pr = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    n = min(len(ts), len(pr))
    acc = {k: [] for k in ("path", "estimation", "prediction", "mpc_start", "heading", "smith")}
    turn, cross = [], []
    for k in range(n):
        r = ts[k]
        if r["t"] < 10.0 or int(r["mode"]) != 0:
            continue
        acc["path"].append(r["path_error_rad"])
        (turn if abs(r["true_phi"]) >= 0.35 else cross).append(r["path_error_rad"])
        acc["estimation"].append(gc(r["est_theta"], r["est_phi"], r["true_theta"], r["true_phi"]))
        d = int(pr[k]["delay_steps"])
        if d > 0 and not math.isnan(pr[k]["pred_theta"]):
            acc["mpc_start"].append(pr[k]["ref_distance"])
            if k + d < n:
                t2 = ts[k + d]
                acc["prediction"].append(gc(pr[k]["pred_theta"], pr[k]["pred_phi"],
                                            t2["true_theta"], t2["true_phi"]))
                acc["smith"].append(wrap(r["gamma_hat"] - t2["true_gamma"]))
            if k - d >= 0:
                acc["heading"].append(wrap(r["true_gamma"] - ts[k - d]["gamma_cmd"]))
    out = {k: rms(v) for k, v in acc.items()}
    tot = sum(x * x for x in turn) + sum(x * x for x in cross)
    out["path_turns"] = rms(turn)
    out["path_crossing"] = rms(cross)
    out["turn_share_of_squared_error"] = sum(x * x for x in turn) / tot if tot > 0 else 0.0
    out["turn_share_of_time"] = len(turn) / max(1, len(turn) + len(cross))
    out["cycles"] = len(acc["path"])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--json")
    a = ap.parse_args()
    rows = {run: budget(run) for run in a.runs}
    keys = ["path", "estimation", "prediction", "mpc_start", "heading", "smith", "path_turns",
            "path_crossing", "turn_share_of_squared_error", "turn_share_of_time"]
    print("| run | " + " | ".join(keys) + " |")
    print("|---|" + "---|" * len(keys))
    for run, b in rows.items():
        print(f"| {run} | " + " | ".join(f"{b[k]:.4f}" for k in keys) + " |")
    if len(rows) > 1:
        print("| median | " + " | ".join(
            f"{statistics.median(b[k] for b in rows.values()):.4f}" for k in keys) + " |")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
