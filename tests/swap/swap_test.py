#!/usr/bin/env python3
"""Integration tests of the checked hand-over (issue 14 item 3; deploy/kite-swap).

  tests/swap/swap_test.py BIN_DIR CASE [--duration S] [--keep DIR]

CTest runs each CASE inside its own network namespace (tests/netns/run_in_netns.sh).

Cases (one flight each, deploy/kite-run --swap, secured: every instance its own identity):
  live_estimator_planner   the estimator and the path planner each handed over to a new
  live_mpc_tracking        instance during the flight / the MPC and the tracking loop: for
                           each swap the result is "done", the old instance retired with
                           exit 0, no FALLBACK and no FAULT cycle from the settle time (10 s,
                           before the first swap) to the end, the monitor saw the owner
                           change (within one deadline on a 100 Hz topic), the
                           kite airborne, and the largest step of the steering command delta
                           in the 3 s around each promotion no larger than the flight's own
                           largest step elsewhere (after the settle time)
  refused_mpc_weights      a replacement MPC with other weights (mpc.q_diag [5, 1]) is
                           refused: result "refused" with its largest difference named, the
                           replacement stopped, the owner stays in charge (no FALLBACK, no
                           FAULT, exit 0 of the original MPC at the end), the flight completes
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
KITE_RUN = os.environ.get("KITE_SWAP_TEST_KITE_RUN", os.path.join(ROOT, "deploy", "kite-run"))
FAILS = []
SETTLE_S = 10.0
# The output topic whose change of owner the monitor reports per service (owner_changes) and
# the deadline of the 100 Hz topics (dds.deadline_s, requested: 15 ms effective).
OUTPUT_TOPIC = {"estimator": "kite/state", "path_planner": "guidance/limits",
                "mpc_guidance": "guidance/heading_command", "tracking_loop": "steering/command"}
PERIODIC = {"kite/state", "guidance/heading_command", "steering/command"}
DEADLINE_MS = 16.0


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what, flush=True)
    if not cond:
        FAILS.append(what)
    return cond


def fly(bindir, out, duration, extra):
    cmd = [sys.executable, KITE_RUN, "--bin", bindir, "--duration", str(duration), "--out", out,
           "--settle", str(SETTLE_S), "--quiet"] + extra
    print("$ " + " ".join(cmd), flush=True)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=duration + 180)
    print(r.stdout[-4000:], flush=True)
    try:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        summary = {}
    return r.returncode, summary


def delta_series(out):
    rows = []
    with open(os.path.join(out, "timeseries.csv")) as f:
        for row in csv.DictReader(f):
            try:
                rows.append((float(row["t"]), float(row["delta"])))
            except (KeyError, ValueError):
                pass
    return rows


def largest_step(rows, lo, hi):
    steps = [abs(b[1] - a[1]) for a, b in zip(rows, rows[1:]) if lo <= b[0] <= hi]
    return max(steps) if steps else None


def sim_time_of(rows, wall_offset_s):
    """Sim time at wall_offset_s after the first row (the simulator runs at real time)."""
    return rows[0][0] + wall_offset_s if rows else wall_offset_s


def modes_after(out, t_from):
    """FALLBACK and FAULT rows of timeseries.csv from sim time t_from (mode 1 and 2)."""
    fb = ft = 0
    with open(os.path.join(out, "timeseries.csv")) as f:
        for row in csv.DictReader(f):
            try:
                t, m = float(row["t"]), int(float(row["mode"]))
            except (KeyError, ValueError):
                continue
            if t >= t_from:
                fb += m == 1
                ft += m == 2
    return fb, ft


def check_flight(summary, rc, what, out):
    modes = summary.get("steering_modes") or {}
    check(rc == 0 and summary.get("completed") is True,
          f"{what}: the flight completed (exit {rc}, ended early {summary.get('ended_early')}, "
          f"exit codes {summary.get('exit_codes')})")
    check(summary.get("crashed") is False, f"{what}: kite airborne (min elevation "
          f"{summary.get('min_elevation_rad')} rad)")
    # From the settle time on (every swap starts after it): a stall of the whole machine at
    # the start of a flight (all services miss a deadline together) is not the swap's.
    fb, ft = modes_after(out, SETTLE_S)
    check(fb == 0 and ft == 0, f"{what}: no FALLBACK and no FAULT cycle from {SETTLE_S:g} s on "
          f"({fb} FALLBACK, {ft} FAULT rows; whole flight: {modes})")


def case_live(bindir, out, duration, services):
    n = len(services)
    # Swaps spread over the flight after the settle time; each takes the replacement's start,
    # its sync (>= the min cycles) and the hand-over.
    span = duration - SETTLE_S - 12.0
    at = [SETTLE_S + i * span / n for i in range(n)]
    extra = [a for s, t in zip(services, at) for a in ("--swap", f"{t:.1f}:{s}")]
    rc, summary = fly(bindir, out, duration, extra + ["--swap-args", "--timeout 25"])
    check_flight(summary, rc, "live swap", out)
    swaps = summary.get("swaps", {}).get("list", [])
    check(len(swaps) == n, f"{n} swaps attempted ({len(swaps)})")
    rows = delta_series(out)
    windows = []
    for r in swaps:
        svc = r.get("service")
        st = r.get("steering", {})
        ret = r.get("retired", {})
        check(r.get("result") == "done" and r.get("exit_code") == 0,
              f"{svc}: swap done ({r.get('result')}: {r.get('reason')})")
        check(ret.get("exit_code") in (0, None) and ret.get("instance") is not None,
              f"{svc}: old instance '{ret.get('instance')}' retired cleanly (exit {ret.get('exit_code')})")
        check(st.get("fallback_cycles") == 0 and st.get("fault_cycles") == 0,
              f"{svc}: no FALLBACK/FAULT across the hand-over ({st})")
        # The promotion in sim time: the swap's start (AT_S after the simulator start) plus
        # its wait for sync.
        t_p = sim_time_of(rows, float(r.get("at_s", 0)) + float(r.get("wait_s", 0)))
        windows.append((svc, t_p - 1.0, t_p + 2.0))
    changes = summary.get("owner_changes") or []
    for svc in services:
        topic = OUTPUT_TOPIC[svc]
        ch = [c for c in changes if c.get("topic") == topic]
        gaps = [c.get("gap_ms") for c in ch]
        check(len(ch) >= 1, f"{svc}: the monitor saw the owner of {topic} change ({len(ch)} changes)")
        if topic in PERIODIC:
            check(all(g is not None and g <= DEADLINE_MS for g in gaps),
                  f"{svc}: every gap of {topic} within one deadline ({DEADLINE_MS} ms): {gaps}")
        else:
            print(f"      {svc}: gaps of {topic} (a slow topic, stated only): {gaps}")
    # The flight's own largest step: after the settle time, outside the swap windows.
    own = [abs(b[1] - a[1]) for a, b in zip(rows, rows[1:])
           if b[0] >= SETTLE_S and not any(lo <= b[0] <= hi for _, lo, hi in windows)]
    own_max = max(own) if own else None
    for svc, lo, hi in windows:
        step = largest_step(rows, lo, hi)
        check(step is not None and own_max is not None and step <= own_max,
              f"{svc}: largest delta step across the swap {step} m <= the flight's own {own_max} m "
              f"(sim {lo:.1f}..{hi:.1f} s)")
    for svc in services:  # the exit codes of the replacements (adopted) and the retired
        codes = {k: v for k, v in summary.get("exit_codes", {}).items() if k.split(".")[0] == svc}
        check(len(codes) >= 2 and all(c == 0 for c in codes.values()),
              f"{svc}: every instance stopped cleanly ({codes})")


def case_refused(bindir, out, duration):
    rc, summary = fly(bindir, out, duration, [
        "--swap", f"{SETTLE_S:.0f}:mpc_guidance",
        "--swap-args", "--timeout 12 --set mpc.q_diag=[5,1]"])
    check_flight(summary, rc, "refused swap", out)
    swaps = summary.get("swaps", {})
    r = (swaps.get("list") or [{}])[0]
    check(swaps.get("refused") == 1 and swaps.get("done") == 0,
          f"the swap is refused (done {swaps.get('done')}, refused {swaps.get('refused')})")
    check(r.get("exit_code") == 3, f"kite-swap exit 3 (exit {r.get('exit_code')})")
    check(bool(r.get("sync_field")) and (r.get("sync_max_diff") or 0) > 0 and
          "does not converge" in (r.get("reason") or ""),
          f"the refusal says by how much it differs: {r.get('reason')}")
    check(r.get("replacement_exit_code") == 0,
          f"the replacement stopped cleanly (exit {r.get('replacement_exit_code')})")
    codes = summary.get("exit_codes", {})
    check(codes.get("mpc_guidance") == 0, f"the owner MPC ran to the end (exit {codes.get('mpc_guidance')})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bindir")
    ap.add_argument("case", choices=["live_estimator_planner", "live_mpc_tracking", "refused_mpc_weights"])
    ap.add_argument("--duration", type=float, default=None)
    ap.add_argument("--keep", default=None, help="keep the run directory here")
    a = ap.parse_args()
    out = a.keep or tempfile.mkdtemp(prefix=f"swap_{a.case}_")
    try:
        if a.case == "live_estimator_planner":
            case_live(a.bindir, out, a.duration or 50.0, ["estimator", "path_planner"])
        elif a.case == "live_mpc_tracking":
            case_live(a.bindir, out, a.duration or 50.0, ["mpc_guidance", "tracking_loop"])
        else:
            case_refused(a.bindir, out, a.duration or 30.0)
    finally:
        if FAILS:
            print(f"{len(FAILS)} check(s) failed; run directory {out}", flush=True)
        elif not a.keep:
            shutil.rmtree(out, ignore_errors=True)
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
