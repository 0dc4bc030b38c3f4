"""Reading what a deploy/kite-run run leaves for the benches (not a test).

events.log (kite-monitor --events): "<wall_ns> <kind> <words...>"; a "deadline" line,
"<wall_ns> deadline SERVICE TOPIC COUNT sim_time S", is written when a service's health
report shows a missed-deadline counter grown (so within one health period, 0.5 s, of the
misses). A probe log (kite-bench-wakeup --log): "<realtime_ns> <cpu> <gap_us>".
Used by bench/system/levers.py, bench/system/stall_correlate.py and
bench/replay/record_ab.py.
"""


def deadline_counts(events_path):
    """(wall_ns, service, topic, count, sim_time_s or None) per "deadline" line, in file
    order. Raises OSError when the file cannot be read."""
    out = []
    with open(events_path) as f:
        for line in f:
            w = line.split()
            if len(w) >= 5 and w[1] == "deadline":
                out.append((int(w[0]), w[2], w[3], int(w[4]), float(w[6]) if len(w) >= 7 else None))
    return out


def deadline_increments(events_path):
    """As deadline_counts, with the count replaced by how much that counter grew."""
    last, out = {}, []
    for t, svc, topic, n, sim in deadline_counts(events_path):
        out.append((t, svc, topic, n - last.get((svc, topic), 0), sim))
        last[(svc, topic)] = n
    return out


def first_event(events_path, kind):
    """wall_ns of the first line of that kind, or None. Raises OSError."""
    with open(events_path) as f:
        for line in f:
            w = line.split()
            if len(w) >= 3 and w[1] == kind:
                return int(w[0])
    return None


def probe_gaps(probe_log, over_us=0.0):
    """{cpu: [(realtime_ns, gap_us), ...] sorted} of the gaps over over_us."""
    gaps = {}
    with open(probe_log) as f:
        for line in f:
            t, cpu, us = line.split()
            if float(us) > over_us:
                gaps.setdefault(int(cpu), []).append((int(t), float(us)))
    for g in gaps.values():
        g.sort()
    return gaps
