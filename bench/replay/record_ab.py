#!/usr/bin/env python3
"""record_ab.py: does the recorder add missed deadlines? Variants interleaved.

  bench/replay/record_ab.py BUILD_DIR --duration 40 --rounds 3 \\
      --variant none= --variant rec='--record-args ""' --variant rec_plan=

Each variant is NAME=KITE_RUN_ARGS (shell words appended to `deploy/kite-run --rt
--duration D`); a variant whose args do not contain --record-args still records when its
name starts with "rec" (then --record FILE is added, placement from the --rt plan). The
variants run in order, round after round (A B C A B C ...), so that the drift of the
shared machine's load hits all of them alike. Per run it prints the load average, the
missed deadlines (all counters, and split into the clock = sensor_acquisition's offered
deadline on kite/measurement, and the rest per service), the latency and the recorder's
CPU; at the end the totals per variant. KITE_RUN_ARGS (default "--rt") goes to every run.
Before each run it waits (--max-wait) until no other kite system runs on the machine
(another session's system tests: SCHED_FIFO on the same CPUs), and marks a run during
which one appeared. Files stay in the printed directory (summary.json, events.log, logs/ per run).
"""
import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "bench", "system"))
import kite_events  # noqa: E402


def loadavg():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def kite_systems():
    """How many kite systems run on the machine (tracking loops, ours included)."""
    n = 0
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                with open(f"/proc/{pid}/comm") as f:
                    n += f.read().startswith("kite-tracking")
            except OSError:
                pass
    return n


class Sampler(threading.Thread):
    """Samples once a second whether another kite system (SCHED_FIFO on the same CPUs,
    e.g. another session's system tests) runs beside ours: such runs are not comparable."""

    def __init__(self):
        super().__init__(daemon=True)
        self.samples, self.foreign, self.stop = 0, 0, False
        self.log = []  # (wall ns, another system present)

    def run(self):
        while not self.stop:
            f = kite_systems() > 1
            self.samples += 1
            self.foreign += f
            self.log.append((time.time_ns(), f))
            time.sleep(0.5)


def alone_misses(events_path, log, settle_s=5.0):
    """Missed deadlines (counter increments from events.log) and seconds of flight, both
    counted only while no other kite system ran (0.5 s samples, +-1 s margin) and after
    the first settle_s of the flight. Returns (misses, clock misses, seconds)."""
    try:
        incs = [(t, svc == "sensor_acquisition", n)
                for t, svc, _, n, _ in kite_events.deadline_increments(events_path)]
        t_first = kite_events.first_event(events_path, "mode")
    except OSError:
        return None
    if t_first is None or not log:
        return None
    t_from = t_first + int(settle_s * 1e9)
    bad = [t for t, f in log if f]
    ok = lambda t: t >= t_from and not any(abs(t - b) <= 1.0e9 for b in bad)
    secs = 0.5 * sum(1 for t, f in log if ok(t))
    m = sum(n for t, c, n in incs if ok(t))
    mc = sum(n for t, c, n in incs if c and ok(t))
    return m, mc, secs


def wait_quiet(max_wait):
    """Waits (up to max_wait s) until no other kite system has run for 3 s."""
    t0, quiet_since = time.time(), None
    while time.time() - t0 < max_wait:
        if kite_systems() == 0:
            quiet_since = quiet_since or time.time()
            if time.time() - quiet_since >= 3.0:
                return time.time() - t0
        else:
            quiet_since = None
        time.sleep(0.5)
    return None


def run(build, tmp, name, extra, duration, rnd, max_wait):
    waited = wait_quiet(max_wait)
    if waited is None:
        print(f"   (another kite system still running after {max_wait} s: running anyway)")
    elif waited > 4:
        print(f"   (waited {waited:.0f} s for another kite system to end)")
    out = os.path.join(tmp, f"{name}_{rnd}")
    cmd = [os.path.join(ROOT, "deploy", "kite-run"), "--bin", os.path.join(build, "bin"),
           "--duration", str(duration), "--out", out, "--quiet"]
    cmd += shlex.split(os.environ.get("KITE_RUN_ARGS", "--rt"))
    args = shlex.split(extra)
    if name.startswith("rec") or "--record-args" in args:
        cmd += ["--record", os.path.join(out, "all.mcap")]
    cmd += args
    la0 = loadavg()
    sampler = Sampler()
    sampler.start()
    subprocess.run(cmd, check=False)
    sampler.stop = True
    la1 = loadavg()
    foreign = sampler.foreign / max(1, sampler.samples)
    alone = alone_misses(os.path.join(out, "events.log"), sampler.log)
    try:
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        print(f"{name} round {rnd}: no summary")
        return None
    svc = s.get("services") or {}
    per = {}
    for sname, v in svc.items():
        for topic, n in (v.get("deadlines") or {}).items():
            if n:
                per[f"{sname}:{topic}"] = n
    total = sum(per.values())
    clock = per.get("sensor_acquisition:kite/measurement", 0)
    cpu = (s.get("cpu_s") or {}).get("recorder")
    lat = s.get("latency_us") or {}
    modes = s.get("steering_modes") or {}
    r = {"name": name, "round": rnd, "load": f"{la0} -> {la1}", "total": total, "clock": clock,
         "per": per, "p50": lat.get("p50"), "p99": lat.get("p99"), "max": lat.get("max"),
         "fallback": modes.get("fallback", modes.get("FALLBACK")),
         "recorder_cpu_pct": None if cpu is None else 100.0 * cpu / (duration + 1.5),
         "completed": s.get("completed"), "foreign": foreign, "alone": alone, "out": out}
    print(f"{name:12s} r{rnd} load {r['load']:22s} missed {total:4d} (clock {clock:3d}) "
          f"lat p50/p99/max {r['p50']}/{r['p99']}/{r['max']} us"
          + ("" if cpu is None else f" recorder {r['recorder_cpu_pct']:.2f} %")
          + ("" if r["completed"] else " NOT COMPLETED")
          + (f" OTHER KITE SYSTEM RUNNING {100 * foreign:.0f} % of the time" if foreign else ""),
          flush=True)
    if alone:
        print(f"   alone after start-up: {alone[0]} missed (clock {alone[1]}) in {alone[2]:.1f} s", flush=True)
    print("   " + ", ".join(f"{k} {v}" for k, v in sorted(per.items())), flush=True)
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--variant", action="append", required=True, metavar="NAME=ARGS")
    ap.add_argument("--json", default=None, help="write all results here")
    ap.add_argument("--max-wait", type=float, default=180.0,
                    help="[s] before each run, wait this long at most for other kite systems to end")
    a = ap.parse_args()
    variants = []
    for v in a.variant:
        name, _, extra = v.partition("=")
        variants.append((name, extra))
    tmp = tempfile.mkdtemp(prefix="kite_record_ab.")
    print(f"files in {tmp}", flush=True)
    results = []
    for rnd in range(a.rounds):
        for name, extra in variants:
            r = run(os.path.abspath(a.build), tmp, name, extra, a.duration, rnd, a.max_wait)
            if r:
                results.append(r)
    print("\n(*: another kite system ran beside it)")
    print("variant        runs  missed per run            clock per run       latency p50 / p99 [us]")
    for name, _ in variants:
        rs = [r for r in results if r["name"] == name]
        print(f"{name:14s} {len(rs):4d}  {' / '.join(str(r['total']) + ('*' if r['foreign'] else '') for r in rs):25s} "
              f"{' / '.join(str(r['clock']) for r in rs):19s} "
              f"{' / '.join(str(r['p50']) for r in rs)} ; {' / '.join(str(r['p99']) for r in rs)}")
        al = [r["alone"] for r in rs if r["alone"]]
        secs = sum(x[2] for x in al)
        if secs > 0:
            print(f"{'':14s}       alone after start-up: {sum(x[0] for x in al)} missed (clock "
                  f"{sum(x[1] for x in al)}) in {secs:.0f} s = {60.0 * sum(x[0] for x in al) / secs:.1f} "
                  f"per minute (clock {60.0 * sum(x[1] for x in al) / secs:.1f})")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
