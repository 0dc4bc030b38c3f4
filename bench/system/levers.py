#!/usr/bin/env python3
"""levers.py: the real-time levers of issue 5 side by side (a benchmark, not a test).

  bench/system/levers.py [--duration S] [--repeat N] [--bin DIR] [VARIANT ...]

Runs deploy/kite-run (paper scenario, real time) once per variant and repetition, the
variants interleaved so that the load of the shared machine spreads over all of them, and
prints per run: the load average at the start, end-to-end latency (measurement stamp ->
steering/command publication) p50/p99/max, the missed deadlines summed over all readers
and writers, and those after the start-up (sim time > --startup s, from the monitor's
deadline events), and steering modes. Variants (default: all):
  none           no levers
  chain          --rt --rt-plan chain (plant and chain on CPU 1, priorities falling downstream)
  pipeline-sim0  --rt --rt-plan pipeline-sim0 (the plant alone at the top of CPU 0)
  pipeline       --rt (the default plan: plant and chain on CPU 1, priorities rising
                 downstream, plant lowest; MPC and planner on CPU 0)
  pipeline-nods  pipeline with dds.data_sharing=false (transports instead of data-sharing)
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bench", "system"))
import kite_events  # noqa: E402
VARIANTS = {
    "none": ["--no-rt"],
    "chain": ["--rt", "--rt-plan", "chain"],
    "pipeline-sim0": ["--rt", "--rt-plan", "pipeline-sim0"],
    "pipeline": ["--rt"],
    "pipeline-nods": ["--rt", "--set", "dds.data_sharing=false"],
}


def misses_after(events, startup_s):
    """Missed deadlines (all services, all topics) counted after sim time startup_s."""
    try:
        incs = kite_events.deadline_increments(events)
    except OSError:
        return None
    return sum(n for _, _, _, n, sim in incs if sim is not None and sim > startup_s)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("variants", nargs="*", default=list(VARIANTS))
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--startup", type=float, default=5.0, help="sim seconds counted as start-up")
    ap.add_argument("--bin", default=None)
    a = ap.parse_args()
    for v in a.variants:
        if v not in VARIANTS:
            sys.exit(f"levers.py: unknown variant {v} (known: {', '.join(VARIANTS)})")
    rows = []
    for r in range(a.repeat):
        for v in a.variants:
            out = tempfile.mkdtemp(prefix=f"kite_levers_{v}_")
            load = os.getloadavg()[0]
            cmd = [os.path.join(ROOT, "deploy", "kite-run"), "--quiet", "--duration", str(a.duration),
                   "--out", out] + VARIANTS[v] + (["--bin", a.bin] if a.bin else [])
            rc = subprocess.call(cmd)
            try:
                s = json.load(open(os.path.join(out, "summary.json")))
            except (OSError, ValueError):
                print(f"{v}: no summary (exit {rc}), see {out}")
                continue
            lat = s["latency_us"]
            row = {"variant": v, "run": r, "load": round(load, 2), "p50_us": round(lat["p50"]),
                   "p99_us": round(lat["p99"]), "max_us": round(lat["max"]),
                   "missed_total": sum(s["deadline_missed"].values()),
                   "missed_after_startup": misses_after(os.path.join(out, "events.log"), a.startup),
                   "modes": s["steering_modes"], "completed": s["completed"], "out": out}
            rows.append(row)
            print(json.dumps(row), flush=True)
    print(f"\n{'variant':14s} {'load':>5s} {'p50':>6s} {'p99':>6s} {'max':>6s} {'missed':>6s} {'after':>6s}  [us]")
    for row in rows:
        print(f"{row['variant']:14s} {row['load']:5.2f} {row['p50_us']:6d} {row['p99_us']:6d} {row['max_us']:6d} "
              f"{row['missed_total']:6d} {row['missed_after_startup'] if row['missed_after_startup'] is not None else -1:6d}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
