#!/usr/bin/env python3
"""viewer_load.py: does a viewer with clients slow the flight? (inside a network namespace)

Interleaved kite-run flights: without a viewer, and with kite-run --viewer (nice 10) plus
CLIENTS Foxglove clients (one Node process at nice 19) subscribed to every channel and (--stalled) one client that subscribes to
everything and never reads. Per run: missed deadlines (all topics, kite-run's
summary.json), end-to-end latency p50/p99/max, the viewer's CPU (summary cpu_s, from
/proc). Writes OUT/figures.json and prints a table.

--check: exit 1 unless the runs with a viewer stay within the spread of the runs without
(median of the viewer runs <= maximum of the baseline runs, for missed deadlines and
latency p99), the stalled client was closed by the viewer, and every run completed.

  tests/netns/run_in_netns.sh python3 tests/viewer/viewer_load.py --bin build/bin \\
      --out /tmp/vl --runs 3 --duration 30 --clients 10 --stalled --check
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def wait_http(url, timeout_s=20.0):
    t_end = time.time() + timeout_s
    while time.time() < t_end:
        try:
            urllib.request.urlopen(url, timeout=1).read()
            return True
        except OSError:
            time.sleep(0.2)
    return False


def nice():
    # The clients stand for browsers and Foxglove on the operator's screen, usually another
    # computer: here they share the two cores, at the lowest priority.
    os.nice(19)


def one_run(args, i, viewer):
    out = os.path.join(args.out, f"run{i:02d}-{'viewer' if viewer else 'base'}")
    cmd = [sys.executable, os.path.join(ROOT, "deploy", "kite-run"), "--bin", args.bin,
           "--duration", str(args.duration), "--out", out, "--quiet"]
    if viewer:
        cmd.append("--viewer")
    run = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    clients = []
    if viewer:
        nd = os.path.join(ROOT, "tests", "node")
        if not wait_http("http://127.0.0.1:8765/"):
            print(f"run {i}: the viewer never answered", file=sys.stderr)
        else:
            secs = str(max(1.0, args.duration - 2.0))
            log = open(os.path.join(args.out, f"run{i:02d}-clients.txt"), "w")
            if args.clients > 0:
                clients.append(subprocess.Popen(["node", "check_viewer.mjs", "many", "ws://127.0.0.1:8765", secs,
                                                 str(args.clients)], cwd=nd, stdout=log, stderr=subprocess.STDOUT,
                                                preexec_fn=nice))
            if args.stalled:
                clients.append(subprocess.Popen(["node", "check_viewer.mjs", "stall", "ws://127.0.0.1:8765", secs],
                                                cwd=nd, stdout=log, stderr=subprocess.STDOUT, preexec_fn=nice))
    rc = run.wait()
    client_rcs = [c.wait() for c in clients]
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    fig = {
        "run": i, "viewer": viewer, "completed": s.get("completed") and rc == 0,
        "deadline_missed": sum(s.get("deadline_missed", {}).values()),
        "deadline_missed_by_topic": s.get("deadline_missed", {}),
        "latency_p50_us": s["latency_us"].get("p50"), "latency_p99_us": s["latency_us"].get("p99"),
        "latency_max_us": s["latency_us"].get("max"),
        "client_exit_codes": client_rcs,
    }
    if viewer:
        cpu = (s.get("cpu_s") or {}).get("viewer")
        fig["viewer_cpu_s"] = cpu
        fig["viewer_cpu_percent"] = None if cpu is None else 100.0 * cpu / args.duration
        try:
            with open(os.path.join(out, "viewer.json")) as f:
                fig["viewer_counters"] = json.load(f)
        except (OSError, ValueError):
            fig["viewer_counters"] = None
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--runs", type=int, default=3, help="runs of each kind")
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--clients", type=int, default=10)
    ap.add_argument("--stalled", action="store_true")
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    nm = os.path.join(ROOT, "tests", "node", "node_modules")
    if not all(os.path.isdir(os.path.join(nm, p)) for p in ("@foxglove/ws-protocol", "ws")) or \
            not os.path.exists(os.path.join(args.bin, "kite-viewer")):
        print("skip: tests/node/node_modules or kite-viewer missing (deploy/setup.sh)")
        return 77
    os.makedirs(args.out, exist_ok=True)
    figs = []
    for i in range(2 * args.runs):
        viewer = (i % 2) == 1  # base, viewer, base, viewer, ...
        figs.append(one_run(args, i, viewer))
        f = figs[-1]
        print(f"run {i:2d} {'viewer' if viewer else 'base  '}: missed {f['deadline_missed']:4d}, latency p50 "
              f"{f['latency_p50_us']} p99 {f['latency_p99_us']} max {f['latency_max_us']} us"
              + (f", viewer cpu {f['viewer_cpu_percent']:.1f} %" if viewer and f.get('viewer_cpu_percent') is not None else "")
              + (f", counters {f['viewer_counters']}" if viewer else ""), flush=True)
    base = [f for f in figs if not f["viewer"]]
    view = [f for f in figs if f["viewer"]]
    res = {
        "clients": args.clients, "stalled": args.stalled, "duration_s": args.duration, "runs": figs,
        "base_missed": [f["deadline_missed"] for f in base], "viewer_missed": [f["deadline_missed"] for f in view],
        "base_p99_us": [f["latency_p99_us"] for f in base], "viewer_p99_us": [f["latency_p99_us"] for f in view],
        "viewer_cpu_percent": [f.get("viewer_cpu_percent") for f in view],
    }
    with open(os.path.join(args.out, "figures.json"), "w") as fo:
        json.dump(res, fo, indent=2)
    print(f"missed deadlines: without viewer {res['base_missed']}, with {res['viewer_missed']}")
    print(f"latency p99 [us]: without viewer {res['base_p99_us']}, with {res['viewer_p99_us']}")
    print(f"viewer cpu [%]: {res['viewer_cpu_percent']}")
    if not args.check:
        return 0
    problems = []
    if not all(f["completed"] for f in figs):
        problems.append("a run did not complete")
    if statistics.median(res["viewer_missed"]) > max(res["base_missed"]):
        problems.append("missed deadlines with the viewer above the spread without")
    if statistics.median(res["viewer_p99_us"]) > max(res["base_p99_us"]):
        problems.append("latency p99 with the viewer above the spread without")
    if args.stalled and not all((f.get("viewer_counters") or {}).get("clients_closed_stalled", 0) >= 1 for f in view):
        problems.append("the client that never reads was not closed as stalled")
    if any(rc != 0 for f in view for rc in f["client_exit_codes"]):
        problems.append("a client failed (each of the clients must get its messages)")
    for p in problems:
        print("FAIL: " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
