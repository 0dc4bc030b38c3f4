#!/usr/bin/env python3
"""Set a run's missed deadlines beside the machine's own stalls.

    stall_correlate.py RUN_DIR PROBE_LOG [--window-s 0.7] [--over-ms 5]

RUN_DIR is a deploy/kite-run output (events.log: the monitor's "<wall_ns> deadline SVC
TOPIC N ..." lines, written when a service's health report shows a counter grown).
PROBE_LOG is `kite-bench-wakeup --log` of the same time ("<realtime_ns> <cpu> <gap_us>":
a SCHED_FIFO 46 thread per CPU, above every service, that could not run for that long).
Deadline events within 0.3 s of each other form one episode; the counter grew somewhere in
the health period before the report, so each episode is checked for a probe gap over
--over-ms in the --window-s before it. The base rate is the same check at every 10 ms of
the run: how often such a window holds a stall by chance.
"""
import argparse
import bisect
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import kite_events  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("probe_log")
    ap.add_argument("--window-s", type=float, default=0.7)
    ap.add_argument("--over-ms", type=float, default=5.0)
    a = ap.parse_args()
    events = [(t, svc, topic)
              for t, svc, topic, _, _ in kite_events.deadline_counts(os.path.join(a.run_dir, "events.log"))]
    gaps = kite_events.probe_gaps(a.probe_log, a.over_ms * 1000.0)
    if not events:
        print("no missed deadlines in the run")
        return 0
    win = int(a.window_s * 1e9)
    episodes = []
    for t, svc, topic in sorted(events):
        if episodes and t - episodes[-1]["end"] < 300_000_000:
            episodes[-1]["end"] = t
            episodes[-1]["who"].add(f"{svc}:{topic}")
        else:
            episodes.append({"start": t, "end": t, "who": {f"{svc}:{topic}"}})

    def stalls(t_end):
        out = {}
        for cpu, g in gaps.items():
            i = bisect.bisect_left(g, (t_end - win, 0.0))
            j = bisect.bisect_right(g, (t_end, float("inf")))
            if j > i:
                out[cpu] = max(us for _, us in g[i:j]) / 1000.0
        return out

    hit = 0
    t0 = episodes[0]["start"]
    for e in episodes:
        s = stalls(e["start"])
        hit += bool(s)
        where = ", ".join(f"cpu {c} {ms:.1f} ms" for c, ms in sorted(s.items())) or "none"
        print(f"episode at {(e['start'] - t0) * 1e-9:8.2f} s: {len(e['who']):2d} counters; "
              f"longest probe stall in the {a.window_s:.1f} s before: {where}")
    t_first = min(t for t, _, _ in events) - 5_000_000_000
    t_last = max(t for t, _, _ in events)
    samples = range(t_first, t_last, 10_000_000)
    base = sum(bool(stalls(t)) for t in samples) / max(1, len(samples))
    print(f"episodes with a probe stall over {a.over_ms:.0f} ms before them: {hit} of "
          f"{len(episodes)}; base rate (any {a.window_s:.1f} s window of the run): {base:.0%}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
