#!/usr/bin/env python3
"""timing_report.py TIMING_CSV [--late-ms 1]: where the late writes of a timed replay come from.

Reads kite-replay --timing-csv (target_ns,actual_ns,written_ns,topic; ns since t0) and
prints the timing error (actual - target) p50/p99/max, then groups the messages later
than --late-ms into episodes (late messages whose targets lie within 200 ms of each
other) and classifies each episode by its first late message:
  woke-late   the replay thread started the write late although the write before it
              had ended in time (it was not running: preempted / the VM stalled);
  slow-write  the write before it (or its own predecessor in a back-to-back burst) took
              longer than --late-ms, and the following messages waited behind it.
The share of messages inside episodes is what moves p99 across 1 ms: 1 % of 500
messages/s is 5 messages/s, so a single 100 ms stall (about 50 messages late) every
10 s is enough.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "common", "stats"))
import percentile  # noqa: E402  (the project's one percentile rule, nearest rank)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--late-ms", type=float, default=1.0)
    a = ap.parse_args()
    rows = []
    with open(a.csv) as f:
        for r in csv.DictReader(f):
            rows.append((int(r["target_ns"]), int(r["actual_ns"]), int(r["written_ns"]), r["topic"]))
    if not rows:
        print("no rows")
        return 1
    err = sorted(r[1] - r[0] for r in rows)
    q = lambda p: percentile.percentile_of_sorted(err, p) * 1e-6
    dur = (rows[-1][0] - rows[0][0]) * 1e-9
    wr = sorted(r[2] - r[1] for r in rows)
    wq = lambda p: percentile.percentile_of_sorted(wr, p) * 1e-6
    late_ns = a.late_ms * 1e6
    late = [i for i, r in enumerate(rows) if r[1] - r[0] > late_ns]
    print(f"n={len(rows)} over {dur:.1f} s; timing error [ms] p50 {q(0.5):.3f} p99 {q(0.99):.3f} "
          f"p99.9 {q(0.999):.3f} max {err[-1] * 1e-6:.3f}; late > {a.late_ms} ms: {len(late)} "
          f"({100.0 * len(late) / len(rows):.2f} %)")
    print(f"write duration [ms] p50 {wq(0.5):.3f} p99 {wq(0.99):.3f} max {wr[-1] * 1e-6:.3f}")
    episodes = []
    for i in late:
        if episodes and rows[i][0] - rows[episodes[-1][-1]][0] <= 200e6:
            episodes[-1].append(i)
        else:
            episodes.append([i])
    kinds = {"woke-late": 0, "slow-write": 0}
    msgs = {"woke-late": 0, "slow-write": 0}
    for ep in episodes:
        i = ep[0]
        prev_write = rows[i - 1][2] - rows[i - 1][1] if i > 0 else 0
        prev_end_late = rows[i - 1][2] - rows[i][0] if i > 0 else 0
        kind = "slow-write" if (prev_write > late_ns and prev_end_late > late_ns) else "woke-late"
        kinds[kind] += 1
        msgs[kind] += len(ep)
        worst = max(rows[j][1] - rows[j][0] for j in ep)
        print(f"  episode at {rows[i][0] * 1e-9:8.3f} s: {len(ep):4d} late, worst {worst * 1e-6:7.3f} ms, "
              f"{kind} (write before: {prev_write * 1e-6:.3f} ms, {rows[i - 1][3] if i > 0 else '-'})")
    print(f"episodes: woke-late {kinds['woke-late']} ({msgs['woke-late']} messages), "
          f"slow-write {kinds['slow-write']} ({msgs['slow-write']} messages)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
