#!/usr/bin/env python3
"""Figures of issue 14 (hot standbys and the checked hand-over), not a CI test.

  tests/netns/run_in_netns.sh python3 bench/swap/figures.py --bin BUILD/bin [--kills 20]
      [--services estimator,path_planner,mpc_guidance,tracking_loop] [--cost-s 40]
      [--out DIR] [--json FILE] [--only takeover|cost|swaps]

takeover  one flight per service with --standby SERVICE, killing the current owner and
          restarting it alternately (kill a, restart a, kill b, restart b, ... every
          --period s): the takeover gaps of the owner changes the monitor reports
          (summary.json owner_changes, gap_ms), p50 and max over the kills;
cost      the cost of a standby: two flights of --cost-s s, without and with --standby of
          all four services: CPU seconds per process and the chain latency (measurement
          stamp to steering/command publication, p50/p99/max);
swaps     one flight per service with --swap (a replacement of the same build: done) and
          one with a replacement MPC of other weights (refused): done/refused, the largest
          steering/command interval across the hand-over.
Each flight is deploy/kite-run (secured, real-time levers where permitted), bounded by its
--duration. Prints a table and writes --json.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
KITE_RUN = os.path.join(ROOT, "deploy", "kite-run")
ALL = ["estimator", "path_planner", "mpc_guidance", "tracking_loop"]


def fly(bindir, out, duration, extra):
    cmd = [sys.executable, KITE_RUN, "--bin", bindir, "--duration", f"{duration:g}", "--out", out,
           "--quiet"] + extra
    print("$ " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=duration + 240)
    try:
        with open(os.path.join(out, "summary.json")) as f:
            return r.returncode, json.load(f)
    except (OSError, ValueError):
        print(r.stdout[-3000:])
        return r.returncode, {}


def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * len(v)))] if v else None


def takeover(args, base):
    res = {}
    for svc in args.services:
        faults, t = [], args.start
        names = [svc, svc + ".b"]
        for k in range(args.kills):
            n = names[k % 2]
            faults += ["--fault", f"{n}:{t:.1f}:{t + args.period / 2:.1f}"]
            t += args.period
        duration = t + 3.0
        rc, s = fly(args.bin, os.path.join(base, f"takeover_{svc}"), duration,
                    ["--standby", svc] + faults)
        ch = s.get("owner_changes", [])
        gaps = [c["gap_ms"] for c in ch if c.get("gap_ms") is not None]
        modes = s.get("steering_modes") or {}
        res[svc] = {"kills": args.kills, "owner_changes": len(ch), "gap_ms_p50": pct(gaps, 0.5),
                    "gap_ms_max": max(gaps) if gaps else None, "gaps_ms": gaps,
                    "fault_cycles": modes.get("fault"), "fallback_cycles": modes.get("fallback"),
                    "crashed": s.get("crashed"), "exit": rc}
        print(f"takeover {svc}: {res[svc]['owner_changes']} owner changes for {args.kills} kills, gap "
              f"p50 {res[svc]['gap_ms_p50']} ms max {res[svc]['gap_ms_max']} ms, FAULT "
              f"{modes.get('fault')}, FALLBACK {modes.get('fallback')}, crashed {s.get('crashed')}",
              flush=True)
    return res


def cost(args, base):
    res = {}
    for label, extra in (("without", []), ("with", ["--standby", ",".join(ALL)])):
        rc, s = fly(args.bin, os.path.join(base, f"cost_{label}"), args.cost_s, extra)
        cpu = s.get("cpu_s", {})
        res[label] = {"latency_us": s.get("latency_us"), "cpu_s": cpu,
                      "cpu_total_s": round(sum(v for v in cpu.values() if v), 3),
                      "deadline_missed": s.get("deadline_missed"), "exit": rc,
                      "steering_modes": s.get("steering_modes")}
        print(f"cost {label} standbys: latency {s.get('latency_us')}, cpu total "
              f"{res[label]['cpu_total_s']} s over {args.cost_s:g} s", flush=True)
    return res


def swaps(args, base):
    res = {"done": 0, "refused": 0, "other": 0, "list": []}
    runs = [(svc, []) for svc in args.services]
    runs.append(("mpc_guidance", ["--swap-args", "--timeout 12 --set mpc.q_diag=[5,1]"]))
    for i, (svc, extra) in enumerate(runs):
        rc, s = fly(args.bin, os.path.join(base, f"swap_{i}_{svc}"), 35.0,
                    ["--swap", f"12:{svc}"] + (extra or ["--swap-args", "--timeout 20"]))
        for r in (s.get("swaps") or {}).get("list", []):
            k = r.get("result") if r.get("result") in ("done", "refused") else "other"
            res[k] += 1
            st = r.get("steering") or {}
            res["list"].append({"service": svc, "result": r.get("result"), "reason": r.get("reason"),
                                "max_interval_ms": st.get("max_interval_ms"),
                                "fallback": st.get("fallback_cycles"), "fault": st.get("fault_cycles"),
                                "sync_max_diff": r.get("sync_max_diff"), "flight_modes": s.get("steering_modes")})
            print(f"swap {svc}: {r.get('result')} ({r.get('reason') or ''}) steering max interval "
                  f"{st.get('max_interval_ms')} ms", flush=True)
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--period", type=float, default=4.0, help="seconds between kills")
    ap.add_argument("--start", type=float, default=12.0, help="first kill [s after the simulator start]")
    ap.add_argument("--services", default=",".join(ALL))
    ap.add_argument("--cost-s", type=float, default=40.0)
    ap.add_argument("--only", choices=["takeover", "cost", "swaps"], action="append")
    ap.add_argument("--out", default=None)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    args.services = [s for s in args.services.split(",") if s]
    base = args.out or tempfile.mkdtemp(prefix="swap_figures_")
    only = args.only or ["takeover", "cost", "swaps"]
    out = {}
    if "cost" in only:
        out["cost"] = cost(args, base)
    if "swaps" in only:
        out["swaps"] = swaps(args, base)
    if "takeover" in only:
        out["takeover"] = takeover(args, base)
    text = json.dumps(out, indent=2)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
