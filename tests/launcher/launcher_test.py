#!/usr/bin/env python3
"""Integration tests of deploy/kite-run's supervision (issue 12, item 3).

  tests/launcher/launcher_test.py BIN_DIR CASE

CTest runs each CASE inside its own network namespace (tests/netns/run_in_netns.sh), so
kite-run does not re-execute itself and everything it starts is in that namespace.
Survivors are found by an environment marker: kite-run is started with a unique
KITE_LAUNCHER_TEST_TAG, which every process it starts inherits; a survivor is any process
of the machine whose environment still holds that tag.

Cases:
  bad_options     every option with a bad value: exit 2 within seconds, the option named,
                  nothing started (no logs/ folder), no survivors
  survivors       no process left after a normal end, after SIGINT, SIGTERM and SIGHUP of
                  kite-run (exit 128+N, summary.json still written), after SIGKILL of it
                  (PR_SET_PDEATHSIG)
  monitor_killed  the monitor SIGKILLed mid-flight: the flight completes (completed true,
                  crashed false), the monitor restarted, the gap stated
  config_failure  a configuration every service refuses (--set of a bad value: the
                  pre-flight check) and one service that exits 2 at start (a stand-in
                  executable): kite-run prints that service's error and exits 2
  loss_rule       --loss 10:dds and 10:udp: the rule's counters show about 10 % of the
                  matched datagrams dropped
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import uuid

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# KITE_LAUNCHER_TEST_KITE_RUN: another kite-run (e.g. an older one, to see the tests fail).
KITE_RUN = os.environ.get("KITE_LAUNCHER_TEST_KITE_RUN", os.path.join(ROOT, "deploy", "kite-run"))
FAILS = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what, flush=True)
    if not cond:
        FAILS.append(what)
    return cond


def tagged(tag):
    """Pids of every process whose environment holds the tag (not this one)."""
    needle = f"KITE_LAUNCHER_TEST_TAG={tag}".encode()
    pids = []
    for d in os.listdir("/proc"):
        if not d.isdigit() or int(d) == os.getpid():
            continue
        try:
            with open(f"/proc/{d}/environ", "rb") as f:
                if needle in f.read().split(b"\0"):
                    pids.append(int(d))
        except OSError:
            pass
    return pids


def cmdline(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return "?"


def no_survivors(tag, what, grace=3.0):
    end = time.time() + grace
    left = tagged(tag)
    while left and time.time() < end:
        time.sleep(0.1)
        left = tagged(tag)
    check(not left, f"{what}: no survivors" + (f" (left: {[cmdline(p) for p in left]})" if left else ""))
    for p in left:  # leave the machine clean for the next case
        try:
            os.kill(p, signal.SIGKILL)
        except OSError:
            pass


def kite_run(bindir, args, tag, wait=True, **kw):
    env = dict(os.environ, KITE_LAUNCHER_TEST_TAG=tag)
    cmd = [sys.executable, KITE_RUN, "--bin", bindir] + args
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if not wait:
        return p
    out, err = p.communicate(timeout=300)
    return p.returncode, out, err


def case_bad_options(bindir, tmp):
    missing = os.path.join(tmp, "no_such_folder", "flight.mcap")
    bad = [
        (["--fault", "bogus:2"], "--fault"),
        (["--fault", "estimator:abc"], "--fault"),
        (["--fault", "estimator"], "--fault"),
        (["--fault", "estimator:5:3"], "--fault"),
        (["--fault", "estimator:-1"], "--fault"),
        (["--fault", "estimator:100"], "--fault"),  # after the end of the 10 s flight
        (["--stall", "2:-100"], "--stall"),
        (["--stall", "2:0"], "--stall"),
        (["--stall", "x:100"], "--stall"),
        (["--stall", "2"], "--stall"),
        (["--stall", "bogus:2:100"], "--stall"),
        (["--stall", "estimator:2:nan"], "--stall"),
        (["--stall", "estimator:2:100000"], "--stall"),
        (["--duration", "-5"], "--duration"),
        (["--duration", "0"], "--duration"),
        (["--duration", "nan"], "--duration"),
        (["--duration", "inf"], "--duration"),
        (["--duration", "abc"], "--duration"),
        (["--rate", "0"], "--rate"),
        (["--rate", "-1"], "--rate"),
        (["--rate", "100"], "--rate"),
        (["--udp-port", "70000"], "--udp-port"),
        (["--udp-port", "0"], "--udp-port"),
        (["--udp-port", "x"], "--udp-port"),
        (["--domain-id", "7", "--udp-port", "9150"], "--udp-port"),  # inside domain 7's DDS ports
        (["--domain-id", "-1"], "--domain-id"),
        (["--domain-id", "233"], "--domain-id"),
        (["--domain-id", "1.5"], "--domain-id"),
        (["--record", missing], "--record"),
        (["--record", tmp], "--record"),  # a directory
        (["--record-args", "'unclosed"], "--record-args"),
        (["--scenario", os.path.join(tmp, "nope.yaml")], "--scenario"),
        (["--config", "/dev/null/x"], "--config"),
        (["--out", "/proc/version/x"], "--out"),
        (["--set", "novalue"], "--set"),
        (["--settle", "-1"], "--settle"),
        (["--inject-faults-at", "nan"], "--inject-faults-at"),
        (["--loss", "0"], "--loss"),
        (["--loss", "-5:udp"], "--loss"),
        (["--loss", "101"], "--loss"),
        (["--loss", "5:tcp"], "--loss"),
        (["--loss", "abc:dds"], "--loss"),
        (["--rt-plan", "nope"], "--rt-plan"),
        (["--rt", "--no-rt"], "--no-rt"),
        (["--log-level", "loud"], "--log-level"),
        (["--bin", os.path.join(tmp, "nobin")], "--bin"),
        (["--frobnicate"], "--frobnicate"),
    ]
    for args, opt in bad:
        tag = uuid.uuid4().hex
        out = os.path.join(tmp, "bad_" + tag)
        t0 = time.time()
        full = ["--duration", "10", "--out", out] + args if "--duration" not in args else ["--out", out] + args
        bindir_arg = bindir
        if "--bin" in args:  # the case gives its own
            i = full.index("--bin")
            bindir_arg = full[i + 1]
            del full[i:i + 2]
        rc, _, err = kite_run(bindir_arg, full, tag)
        dt = time.time() - t0
        what = f"bad option {' '.join(args)}"
        check(rc == 2, f"{what}: exit 2 (got {rc})")
        check(opt in err, f"{what}: the message names {opt} ({err.strip().splitlines()[-1:] if err else ''})")
        check("Traceback" not in err, f"{what}: no traceback")
        check(dt < 10.0, f"{what}: answered in {dt:.1f} s")
        check(not os.path.exists(os.path.join(out, "logs")), f"{what}: nothing started (no logs/)")
        no_survivors(tag, what, grace=0.5)


def wait_flying(tag, n=7, timeout=30.0):
    """Wait until the run's n processes exist (the keystore for a secured run is made
    first: seconds of openssl on a loaded machine), then 4 s for discovery and the start."""
    t0 = time.time()
    while len(tagged(tag)) < n and time.time() - t0 < timeout:
        time.sleep(0.2)
    time.sleep(4.0)


def case_survivors(bindir, tmp):
    # A normal end.
    tag = uuid.uuid4().hex
    out = os.path.join(tmp, "normal")
    rc, _, err = kite_run(bindir, ["--quiet", "--duration", "4", "--out", out], tag)
    check(rc == 0, f"normal end: exit 0 (got {rc}; {err.strip()[-300:]})")
    no_survivors(tag, "normal end")
    # A stop signal mid-flight: everything stopped, the summary still written, exit 128+N.
    # One of them while a service is stalled (SIGSTOPped: it cannot act on SIGTERM).
    for sig, extra in ((signal.SIGINT, []), (signal.SIGTERM, ["--stall", "estimator:2:20000"]),
                       (signal.SIGHUP, [])):
        tag = uuid.uuid4().hex
        out = os.path.join(tmp, "sig_" + sig.name)
        p = kite_run(bindir, ["--quiet", "--duration", "30", "--out", out] + extra, tag, wait=False)
        wait_flying(tag)
        check(len(tagged(tag)) >= 7, f"{sig.name}: the flight runs ({len(tagged(tag))} tagged processes)")
        t0 = time.time()
        p.send_signal(sig)
        _, err = p.communicate(timeout=60)
        check(p.returncode == 128 + sig, f"{sig.name}: exit {128 + sig} (got {p.returncode})")
        check(time.time() - t0 < 15.0, f"{sig.name}: stopped in {time.time() - t0:.1f} s")
        try:
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
        except (OSError, ValueError):
            s = {}
        check(s.get("interrupted_by") == sig.name, f"{sig.name}: summary.json written, interrupted_by {s.get('interrupted_by')}")
        check(s.get("completed") is False, f"{sig.name}: not completed")
        no_survivors(tag, sig.name)
    # SIGKILL of the launcher: its children die with it (PR_SET_PDEATHSIG).
    tag = uuid.uuid4().hex
    out = os.path.join(tmp, "sigkill")
    p = kite_run(bindir, ["--quiet", "--duration", "30", "--out", out], tag, wait=False)
    wait_flying(tag)
    check(len(tagged(tag)) >= 7, f"SIGKILL: the flight runs ({len(tagged(tag))} tagged processes)")
    p.kill()
    p.communicate(timeout=30)
    no_survivors(tag, "SIGKILL of kite-run")


def case_monitor_killed(bindir, tmp):
    tag = uuid.uuid4().hex
    out = os.path.join(tmp, "monitor_killed")
    p = kite_run(bindir, ["--quiet", "--duration", "20", "--out", out], tag, wait=False)
    wait_flying(tag)
    time.sleep(3.0)
    mon = [q for q in tagged(tag) if "kite-monitor" in cmdline(q)]
    check(len(mon) == 1, f"one monitor running ({len(mon)})")
    for q in mon:
        os.kill(q, signal.SIGKILL)
    _, err = p.communicate(timeout=120)
    check(p.returncode == 0, f"monitor killed: kite-run exit 0 (got {p.returncode}; {err.strip()[-400:]})")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    check(s.get("completed") is True, "monitor killed: completed true")
    check(s.get("crashed") is False, "monitor killed: crashed false")
    m = s.get("monitor", {})
    check(m.get("lives") == 2, f"monitor restarted once (lives {m.get('lives')})")
    check(len(m.get("ended_early", [])) == 1, "the monitor's end recorded")
    gaps = [g for g in m.get("gaps", []) if g.get("before_life") == 1]
    check(len(gaps) == 1 and gaps[0]["s"] is not None and 0.0 < gaps[0]["s"] < 5.0,
          f"the gap is stated ({gaps})")
    check(s.get("sim_time_s", 0) > 19.0, f"observed to the end (sim time {s.get('sim_time_s')})")
    check(s.get("path_error_rms_rad", -1) > 0, "path error merged over the lives")
    no_survivors(tag, "monitor killed")


def case_config_failure(bindir, tmp):
    # Every service refuses the configuration: the pre-flight check names the key.
    tag = uuid.uuid4().hex
    out = os.path.join(tmp, "config_all")
    rc, _, err = kite_run(bindir, ["--quiet", "--duration", "10", "--out", out,
                                   "--set", "mpc.horizon=-3"], tag)
    check(rc == 2, f"refused configuration: exit 2 (got {rc})")
    check("mpc.horizon" in err, f"refused configuration: the key is named ({err.strip()[-300:]})")
    check(not os.path.exists(os.path.join(out, "summary.json")), "refused configuration: no flight")
    no_survivors(tag, "refused configuration")
    # One service exits 2 at start (a stand-in that passes the pre-flight check).
    fake = os.path.join(tmp, "fakebin")
    os.makedirs(fake, exist_ok=True)
    for f in os.listdir(bindir):
        if f.startswith("kite"):
            dst = os.path.join(fake, f)
            if not os.path.lexists(dst):
                os.symlink(os.path.join(os.path.abspath(bindir), f), dst)
    est = os.path.join(fake, "kite-estimator")
    os.remove(est)
    with open(est, "w") as f:
        f.write("#!/bin/sh\necho '[estimator] [error] estimator.bogus_key: this stand-in refuses it' >&2\nexit 2\n")
    os.chmod(est, 0o755)
    tag = uuid.uuid4().hex
    out = os.path.join(tmp, "config_one")
    t0 = time.time()
    rc, _, err = kite_run(fake, ["--quiet", "--duration", "30", "--out", out], tag)
    check(rc == 2, f"one service refuses: exit 2 (got {rc})")
    check("estimator" in err and "this stand-in refuses it" in err,
          f"one service refuses: its error printed ({err.strip()[-300:]})")
    check(time.time() - t0 < 20.0, f"one service refuses: stopped at once ({time.time() - t0:.1f} s)")
    try:
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        s = {}
    check("estimator" in s.get("refused_configuration", {}), "summary.json: refused_configuration")
    no_survivors(tag, "one service refuses")


def case_loss_rule(bindir, tmp):
    for scope in ("dds", "udp"):
        tag = uuid.uuid4().hex
        out = os.path.join(tmp, "loss_" + scope)
        rc, _, err = kite_run(bindir, ["--quiet", "--duration", "6", "--out", out, "--loss", f"10:{scope}"], tag)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        l = s.get("loss", {})
        seen, dropped = l.get("datagrams_seen") or 0, l.get("datagrams_dropped") or 0
        check(seen > 1000, f"loss {scope}: the rule saw {seen} datagrams")
        check(l.get("as_stated") is True and 8.0 < (l.get("measured_pct") or 0) < 12.0,
              f"loss {scope}: {dropped} of {seen} dropped ({l.get('measured_pct')} %)")
        no_survivors(tag, f"loss {scope}")


CASES = {"bad_options": case_bad_options, "survivors": case_survivors,
         "monitor_killed": case_monitor_killed, "config_failure": case_config_failure,
         "loss_rule": case_loss_rule}


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in CASES:
        print(f"usage: {sys.argv[0]} BIN_DIR {{{'|'.join(CASES)}}}", file=sys.stderr)
        return 2
    tmp = tempfile.mkdtemp(prefix=f"kite_launcher_{sys.argv[2]}_")
    CASES[sys.argv[2]](sys.argv[1], tmp)
    if FAILS:
        print(f"\n{len(FAILS)} check(s) failed; runs in {tmp}", file=sys.stderr)
        return 1
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
