#!/usr/bin/env python3
"""Envelope study of issue 15, item 1: kite-fly flights over mean wind x gusts x line length x seed.

    python3 bench/envelope/envelope.py [--bin DIR] [--quick] [--out PREFIX] [options]

Every flight is one `kite-fly` process (tools/kite_fly: the whole cascade in one process,
deterministic per configuration and seed) on the base scenario (default
config/scenarios/gusty.yaml, 120 s) with, per cell:

    sim.wind.speed_mps = W                   mean wind at the shear's reference height (60 m)
    sim.wind.gusts.enabled = G               the scenario's 1-cos gusts ...
    sim.wind.turbulence.enabled = G          ... and its turbulence, both on or both off
    sim.initial.r_m = L, cascade.initial.r = L   line length: the kite starts at L and the
    sim.winch.enabled = false                    cascade's first guess of r is L (measured);
                                                 the winch is off, so r stays at L (--winch: on)
    sim.seed = S                             S = 1..seeds, the same seeds in every cell

Every metric comes from kite-fly's own summary.json (tools/kite_fly/README.md). For binaries
without `first_identification_s` (before issue 15) it is read from kite-fly's
identifications.csv (the first row with accepted = 1); the record says which.
For a crashed flight the last row of kite-fly's timeseries.csv gives the state at the crash.

Outputs: PREFIX.json (settings, every flight, every cell), PREFIX.csv (one row per cell),
PREFIX.md (the table). Flights run in parallel (--jobs, default: all cores); the result does
not depend on --jobs or on the order (each flight is deterministic for its seed).
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))

FULL_WINDS = [6, 8, 10, 12, 14, 16, 18, 20]
FULL_LENGTHS = [100, 200, 300]
QUICK_WINDS = [6, 12, 20]
QUICK_LENGTHS = [150]

MODE_NAMES = {0: "normal", 1: "fallback", 2: "fault", 3: "starting"}


def flight_overrides(wind, gusts, length, seed, winch, extra, initial_r=None):
    g = "true" if gusts else "false"
    sets = [
        f"sim.wind.speed_mps={wind}",
        f"sim.wind.gusts.enabled={g}",
        f"sim.wind.turbulence.enabled={g}",
        f"sim.initial.r_m={length}",
        f"cascade.initial.r={length if initial_r is None else initial_r}",
        f"sim.winch.enabled={'true' if winch else 'false'}",
        f"sim.seed={seed}",
    ]
    return sets + list(extra)


def phase_of_eight(row):
    """Where on the eight the kite is, from the true state of one timeseries row."""
    phi = row["true_phi"]
    gamma = row["true_gamma"]
    side = "centre" if abs(phi) < 0.15 else ("phi>0 side" if phi > 0 else "phi<0 side")
    vert = "climbing" if math.cos(gamma) > 0.3 else ("diving" if math.cos(gamma) < -0.3 else
                                                       "crosswind")
    return f"{vert}, {side}"


def read_last_rows(path, n=1):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows[-n:]]


def first_accepted_identification(path):
    try:
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                if r.get("accepted") in ("1", "true", "True"):
                    return float(r["t"])
    except OSError:
        return None
    return -1.0


def run_flight(job):
    kite_fly, config, scenario, wind, gusts, length, seed, winch, extra, duration, init_r = job
    out = tempfile.mkdtemp(prefix="envelope-")
    try:
        cmd = [kite_fly, "--config", config, "--scenario", scenario, "--out", out, "--quiet",
               "--snapshots", "1"]
        if duration > 0:
            cmd += ["--duration", str(duration)]
        for s in flight_overrides(wind, gusts, length, seed, winch, extra, init_r):
            cmd += ["--set", s]
        p = subprocess.run(cmd, capture_output=True, text=True)
        rec = {"wind_mps": wind, "gusts": gusts, "length_m": length, "seed": seed}
        if p.returncode == 1:
            # A core refused the configuration at setup (e.g. no initial path): an outcome of
            # the cell, counted as "refused", not a flight.
            rec["refused"] = p.stderr.strip()[-400:]
            return rec
        if p.returncode != 0:
            rec["error"] = f"exit {p.returncode}: {p.stderr.strip()[-400:]}"
            return rec
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        for k in ("crashed", "duration_s", "min_elevation_rad", "min_elevation_t_s",
                  "path_error_rms_rad", "path_error_max_rad", "K_error_rel_rms",
                  "td_error_rel_rms", "td_error_rel_rms_vs_fit",
                  "state_bound_violation_fraction", "fallback_cycles", "fault_cycles",
                  "identifications_accepted", "identifications_rejected",
                  "first_identification_s", "ground_protect_cycles", "mean_K_eff", "mean_t_d_eff", "l_r_min",
                  "l_r_max", "r_end_m"):
            if k in s:
                rec[k] = s[k]
        if "first_identification_s" not in s:
            rec["first_identification_s"] = first_accepted_identification(
                os.path.join(out, "identifications.csv"))
            rec["first_identification_from"] = "identifications.csv"
        if s.get("crashed"):
            rows = read_last_rows(os.path.join(out, "timeseries.csv"), 51)
            last = rows[-1]
            first = rows[0]
            dt = last["t"] - first["t"]
            rec["crash"] = {
                "t_s": last["t"],
                "theta": last["true_theta"], "phi": last["true_phi"],
                "gamma": last["true_gamma"],
                "theta_rate": (last["true_theta"] - first["true_theta"]) / dt if dt > 0 else 0.0,
                "phase": phase_of_eight(last),
                "mode": MODE_NAMES.get(int(last["mode"]), str(int(last["mode"]))),
                "K": last["K"], "t_d": last["t_d"], "K_eff": last["K_eff_true"],
                "t_d_eff": last["t_d_eff_true"], "l_r": last["l_r"], "C0": last["C0"],
                "gamma_cmd": last["gamma_cmd"], "delta": last["delta"],
                "path_error_rad": last["path_error_rad"],
            }
        return rec
    finally:
        shutil.rmtree(out, ignore_errors=True)


def med(v):
    return statistics.median(v) if v else None


def aggregate(flights, winds, gust_opts, lengths):
    cells = []
    for g in gust_opts:
        for w in winds:
            for L in lengths:
                fl = [f for f in flights if f["wind_mps"] == w and f["gusts"] == g
                      and f["length_m"] == L and "error" not in f and "refused" not in f]
                refused = [f for f in flights if f["wind_mps"] == w and f["gusts"] == g
                           and f["length_m"] == L and "refused" in f]
                errors = [f for f in flights if f["wind_mps"] == w and f["gusts"] == g
                          and f["length_m"] == L and "error" in f]
                ok = [f for f in fl if not f["crashed"]]
                idents = [f["first_identification_s"] for f in fl
                          if f.get("first_identification_s") is not None
                          and f["first_identification_s"] >= 0]
                c = {
                    "wind_mps": w, "gusts": g, "length_m": L, "flights": len(fl),
                    "run_errors": len(errors),
                    "refused": len(refused),
                    "refused_reason": refused[0]["refused"] if refused else "",
                    "crashes": sum(1 for f in fl if f["crashed"]),
                    "crashed_seeds": [f["seed"] for f in fl if f["crashed"]],
                    "min_elevation_rad": min((f["min_elevation_rad"] for f in fl), default=None),
                    "min_elevation_median_rad": med([f["min_elevation_rad"] for f in fl]),
                    # Over the flights that did not crash (a crashed flight's RMS ends at the
                    # crash); None when every flight crashed.
                    "path_error_rms_median_rad": med([f["path_error_rms_rad"] for f in ok]),
                    "path_error_rms_max_rad": max((f["path_error_rms_rad"] for f in ok),
                                                  default=None),
                    "K_error_rel_rms_median": med([f["K_error_rel_rms"] for f in ok]),
                    "td_error_rel_rms_median": med([f["td_error_rel_rms"] for f in ok]),
                    "first_identification_median_s": med(idents),
                    "flights_without_identification": sum(
                        1 for f in fl if f.get("first_identification_s") is not None
                        and f["first_identification_s"] < 0),
                    "fallback_cycles_total": sum(f.get("fallback_cycles", 0) for f in fl),
                    "flights_with_fallback": sum(1 for f in fl if f.get("fallback_cycles", 0) > 0),
                    "state_bound_violation_median": med(
                        [f["state_bound_violation_fraction"] for f in ok]),
                }
                cells.append(c)
    return cells


def fmt(x, nd=3):
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.{nd}f}"
    return str(x)


def crash_cell(c):
    s = f"{c['crashes']}/{c['flights']}"
    if c.get("refused"):
        s = (f"{s} (+{c['refused']} refused)" if c["flights"]
             else f"refused {c['refused']}/{c['refused']}")
    return s


def markdown(cells, meta):
    lines = [
        f"Envelope study ({meta['label']}): {meta['flights']} flights ({meta['duration_s']}), "
        f"base `{meta['scenario_rel']}`, seeds 1..{meta['seeds']}, winch "
        f"{'on' if meta['winch'] else 'off (constant line length)'}, kite-fly `{meta['bin']}`.",
        "",
        "| gusts | wind [m/s] | line [m] | crashes | crashed seeds | lowest elev. [rad] "
        "| median lowest [rad] | path err RMS median / max [rad] | K err | t_d err "
        "| first ident. [s] (none) | fallback cycles (flights) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in cells:
        lines.append(
            f"| {'yes' if c['gusts'] else 'no'} | {c['wind_mps']} | {c['length_m']} "
            f"| {crash_cell(c)} | {','.join(map(str, c['crashed_seeds'])) or '-'} "
            f"| {fmt(c['min_elevation_rad'])} | {fmt(c['min_elevation_median_rad'])} "
            f"| {fmt(c['path_error_rms_median_rad'], 4)} / {fmt(c['path_error_rms_max_rad'], 4)} "
            f"| {fmt(c['K_error_rel_rms_median'], 2)} | {fmt(c['td_error_rel_rms_median'], 2)} "
            f"| {fmt(c['first_identification_median_s'], 1)} ({c['flights_without_identification']}) "
            f"| {c['fallback_cycles_total']} ({c['flights_with_fallback']}) |")
    tot = sum(c["crashes"] for c in cells)
    n = sum(c["flights"] for c in cells)
    nref = sum(c.get("refused", 0) for c in cells)
    reasons = sorted({c["refused_reason"].splitlines()[-1] for c in cells if c.get("refused")})
    lines += ["", f"Total: {tot} crashes in {n} flights."
              + (f" {nref} runs refused at setup (kite-fly exit 1, no flight): "
                 + "; ".join(f"`{r}`" for r in reasons) + "." if nref else "")
              + (f" {sum(c['run_errors'] for c in cells)} runs failed." if any(
                  c["run_errors"] for c in cells) else ""),
              "",
              "Path error, K/t_d error (relative RMS, kite-fly's K_error_rel_rms / "
              "td_error_rel_rms) and the state-bound fraction: median over the flights that "
              "did not crash. First ident.: median time of the first accepted identification "
              "(flights with none in brackets). Fallback: total tracking-loop FALLBACK cycles "
              "(flights with any)."]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"),
                    help="directory of the kite-fly binary (default: build/bin)")
    ap.add_argument("--config-dir", default=os.path.join(REPO, "config"),
                    help="directory with default.yaml and scenarios/ (the binaries' own "
                         "config: an older binary rejects newer keys)")
    ap.add_argument("--scenario", default="scenarios/gusty.yaml",
                    help="base scenario, relative to --config-dir")
    ap.add_argument("--quick", action="store_true",
                    help=f"small grid: winds {QUICK_WINDS}, line {QUICK_LENGTHS}, 3 seeds")
    ap.add_argument("--winds", help="comma-separated mean winds [m/s] (default 6..20 step 2)")
    ap.add_argument("--lengths", help="comma-separated line lengths [m] (default 100,200,300)")
    ap.add_argument("--gusts", choices=["both", "on", "off"], default="both")
    ap.add_argument("--seeds", type=int, help="seeds 1..N per cell (default 10, quick 3)")
    ap.add_argument("--duration", type=float, default=0.0,
                    help="flight duration [s] (0: the scenario's, 120 s for gusty)")
    ap.add_argument("--winch", action="store_true", help="winch on (default off)")
    ap.add_argument("--initial-r", type=float,
                    help="cascade.initial.r [m] for every flight (default: the cell's line "
                         "length)")
    ap.add_argument("--set", action="append", default=[], dest="extra",
                    help="extra kite-fly --set key=value for every flight (repeatable)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default=os.path.join(HERE, "results", "envelope"),
                    help="output prefix: PREFIX.json, PREFIX.csv, PREFIX.md")
    ap.add_argument("--label", default="", help="label written into the table")
    ap.add_argument("--from-json", help="re-aggregate the flights of an earlier PREFIX.json "
                                        "(no flights run)")
    a = ap.parse_args()
    if a.from_json:
        with open(a.from_json) as f:
            d = json.load(f)
        for fl in d["flights"]:
            if fl.get("error", "").startswith("exit 1: "):  # older classification
                fl["refused"] = fl.pop("error")[len("exit 1: "):]
        meta = d["meta"]
        if a.label:
            meta["label"] = a.label
        cells = aggregate(d["flights"], meta["winds_mps"], meta["gusts"], meta["lengths_m"])
        return write_results(a.out, meta, cells, d["flights"])

    kite_fly = os.path.join(a.bin, "kite-fly")
    if not os.access(kite_fly, os.X_OK):
        print(f"envelope: no kite-fly in {a.bin}", file=sys.stderr)
        return 2
    config = os.path.join(a.config_dir, "default.yaml")
    scenario = os.path.join(a.config_dir, a.scenario)
    for p in (config, scenario):
        if not os.path.isfile(p):
            print(f"envelope: missing {p}", file=sys.stderr)
            return 2
    winds = ([float(x) for x in a.winds.split(",")] if a.winds else
             (QUICK_WINDS if a.quick else FULL_WINDS))
    winds = [int(w) if float(w).is_integer() else w for w in winds]
    lengths = ([float(x) for x in a.lengths.split(",")] if a.lengths else
               (QUICK_LENGTHS if a.quick else FULL_LENGTHS))
    lengths = [int(x) if float(x).is_integer() else x for x in lengths]
    seeds = a.seeds or (3 if a.quick else 10)
    gust_opts = {"both": [False, True], "on": [True], "off": [False]}[a.gusts]

    jobs = [(kite_fly, config, scenario, w, g, L, s, a.winch, a.extra, a.duration, a.initial_r)
            for g in gust_opts for w in winds for L in lengths for s in range(1, seeds + 1)]
    t0 = time.time()
    flights = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        for i, rec in enumerate(ex.map(run_flight, jobs)):
            flights.append(rec)
            if (i + 1) % 50 == 0 or i + 1 == len(jobs):
                print(f"envelope: {i + 1}/{len(jobs)} flights, {time.time() - t0:.0f} s",
                      file=sys.stderr)
    cells = aggregate(flights, winds, gust_opts, lengths)
    meta = {
        "label": a.label or os.path.basename(a.out),
        "bin": os.path.abspath(a.bin), "config_dir": os.path.abspath(a.config_dir),
        "scenario_rel": a.scenario, "winds_mps": winds, "lengths_m": lengths,
        "gusts": gust_opts, "seeds": seeds, "winch": a.winch, "extra_sets": a.extra,
        "duration_s": f"{a.duration:g} s" if a.duration > 0 else "the scenario's duration", "flights": len(jobs),
        "overrides_per_flight": [x.replace("=true", "=G").replace("=false", "=G")
                                 if "gusts" in x or "turbulence" in x else x
                                 for x in flight_overrides("W", True, "L", "S", a.winch,
                                                           a.extra, a.initial_r)],
        "wall_s": round(time.time() - t0, 1), "jobs": a.jobs,
    }
    return write_results(a.out, meta, cells, flights)


def write_results(out, meta, cells, flights):
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out + ".json", "w") as f:
        json.dump({"meta": meta, "cells": cells, "flights": flights}, f, indent=1)
        f.write("\n")
    keys = [k for k in cells[0].keys()]
    with open(out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for c in cells:
            row = dict(c)
            row["crashed_seeds"] = " ".join(map(str, c["crashed_seeds"]))
            w.writerow(row)
    md = markdown(cells, meta)
    with open(out + ".md", "w") as f:
        f.write(md)
    sys.stdout.write(md)
    bad = [f for f in flights if "error" in f]
    if bad:
        print(f"envelope: {len(bad)} flights failed to run, first: {bad[0]['error']}",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
