#!/usr/bin/env python3
"""bench/system/fault_matrix.py: the loss and stall matrices of issue 12, flown with
deploy/kite-run (paper scenario, real time, one flight at a time).

  bench/system/fault_matrix.py [--matrix loss|stall|all] [--seeds 1,2,3] [--bin DIR]
                               [--duration 40] [--stall-at 15] [--profile full|test]
                               [--json FILE] [--out DIR] [--assert-no-crash]
                               [--only CELL[,CELL]] [-- KITE_RUN_ARGS...]

Loss matrix: --loss PCT:SCOPE of kite-run (an nftables rule on lo's input hook in the
run's own namespace, from the start of the run): 1, 2, 5, 10 % on all UDP (udp) and on
the DDS traffic only (dds), plus 20 % on both; and a baseline without loss.
Stall matrix: --stall SERVICE:AT_S:MS (SIGSTOP of one process, SIGCONT MS later) of each
service and of the simulator for 0.5, 2 and 5 s at --stall-at s after the simulator start.

--profile test (the CTest cases): the loss cells up to 10 % only (8 flights); the stall
matrix as one flight per process with the 0.5 s stall at --stall-at and the 2 s stall
10 s later (6 flights). The 20 % and 5 s cells are the full profile's, reported, not
asserted (issue 12 asks for no crash up to 3 s without measurements).

Seeds: --set sim.seed=N (the simulator's noise; config/default.yaml sim.seed, the paper
scenario sets 1). Every cell is flown once per seed.

Per cell and seed: crashed, completed, lowest elevation, path error RMS, steering mode
cycle counts (normal/fallback/fault/starting, from the monitor), missed deadlines (sum
over topics), measured loss (the rule's counters). Printed as a table; --json writes
every row. --assert-no-crash: exit 1 when a cell that is asserted (see --profile) crashed
or did not complete. Arguments after "--" go to every kite-run (e.g. --no-rt).
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
KITE_RUN = os.path.join(ROOT, "deploy", "kite-run")
STALL_TARGETS = ["sensor_acquisition", "estimator", "path_planner", "mpc_guidance",
                 "tracking_loop", "kite_sim"]
LOSS_ASSERTED = [1, 2, 5, 10]
LOSS_REPORTED = [20]
STALL_ASSERTED_MS = [500, 2000]
STALL_REPORTED_MS = [5000]


def cells(matrix, profile, stall_at):
    """(name, kite-run args, asserted) per cell."""
    out = []
    if matrix in ("loss", "all"):
        if profile == "full":
            out.append(("baseline", [], True))
        for pct in LOSS_ASSERTED + (LOSS_REPORTED if profile == "full" else []):
            for scope in ("udp", "dds"):
                out.append((f"loss {pct}% {scope}", ["--loss", f"{pct}:{scope}"], pct in LOSS_ASSERTED))
    if matrix in ("stall", "all"):
        for svc in STALL_TARGETS:
            if profile == "test":
                a = [f"{svc}:{stall_at:g}:{STALL_ASSERTED_MS[0]}",
                     f"{svc}:{stall_at + 10:g}:{STALL_ASSERTED_MS[1]}"]
                out.append((f"stall {svc} 0.5s+2s", sum((["--stall", x] for x in a), []), True))
            else:
                for ms in STALL_ASSERTED_MS + STALL_REPORTED_MS:
                    out.append((f"stall {svc} {ms / 1000:g}s", ["--stall", f"{svc}:{stall_at:g}:{ms}"],
                                ms in STALL_ASSERTED_MS))
    return out


def fly(args, name, extra, seed, out):
    cmd = [sys.executable, KITE_RUN, "--quiet", "--duration", str(args.duration), "--out", out,
           "--set", f"sim.seed={seed}"] + (["--bin", args.bin] if args.bin else []) + extra + args.kite_run_args
    t0 = time.time()
    with open(out + ".stdout", "w") as f:
        rc = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT).returncode
    s = {}
    try:
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        pass
    modes = s.get("steering_modes") or {}
    loss = s.get("loss") or {}
    return {
        "cell": name, "seed": seed, "args": extra, "rc": rc, "wall_s": round(time.time() - t0, 1),
        "out": out,
        "completed": s.get("completed", False),
        "crashed": s.get("crashed", True),
        "min_elevation_rad": s.get("min_elevation_rad"),
        "path_error_rms_rad": s.get("path_error_rms_rad"),
        "path_error_max_rad": s.get("path_error_max_rad"),
        "steering_modes": modes,
        "deadline_missed_total": sum((s.get("deadline_missed") or {}).values()),
        "deadline_missed": s.get("deadline_missed"),
        "loss_measured_pct": loss.get("measured_pct"),
        "loss_as_stated": loss.get("as_stated"),
        "rt": s.get("rt"),
        "ended_early": s.get("ended_early"),
    }


def fmt(v, spec):
    return format(v, spec) if isinstance(v, (int, float)) else "-"


def print_table(rows, file=sys.stdout):
    h = (f"{'cell':<30} {'seed':>4} {'crash':>5} {'done':>4} {'min_el':>7} {'pe_rms':>7} "
         f"{'normal':>6} {'fallbk':>6} {'fault':>6} {'start':>6} {'dl_miss':>7} {'loss%':>6}")
    print(h, file=file)
    print("-" * len(h), file=file)
    for r in rows:
        m = r["steering_modes"]
        print(f"{r['cell']:<30} {r['seed']:>4} {('YES' if r['crashed'] else 'no'):>5} "
              f"{('yes' if r['completed'] else 'NO'):>4} {fmt(r['min_elevation_rad'], '7.3f')} "
              f"{fmt(r['path_error_rms_rad'], '7.4f')} {fmt(m.get('normal'), '6d')} "
              f"{fmt(m.get('fallback'), '6d')} {fmt(m.get('fault'), '6d')} {fmt(m.get('starting'), '6d')} "
              f"{fmt(r['deadline_missed_total'], '7d')} {fmt(r['loss_measured_pct'], '6.2f')}", file=file)


def main():
    argv = sys.argv[1:]
    passthrough = []
    if "--" in argv:
        i = argv.index("--")
        argv, passthrough = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--matrix", choices=["loss", "stall", "all"], default="all")
    ap.add_argument("--profile", choices=["full", "test"], default="full")
    ap.add_argument("--seeds", default="1", help="comma-separated simulator seeds (sim.seed)")
    ap.add_argument("--bin", default=None, help="directory of the kite-* executables (e.g. an older build)")
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--stall-at", type=float, default=15.0, help="s after the simulator start")
    ap.add_argument("--only", default=None, help="comma-separated substrings of cell names")
    ap.add_argument("--out", default=None, help="directory of the runs (default /tmp/kite_fault_matrix_<pid>)")
    ap.add_argument("--json", default=None, help="write every row (and the table's inputs) here")
    ap.add_argument("--assert-no-crash", action="store_true")
    args = ap.parse_args(argv)
    args.kite_run_args = passthrough
    try:
        seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    except ValueError:
        ap.error(f"--seeds {args.seeds}: expected integers separated by commas")
    if not seeds:
        ap.error("--seeds: none given")
    if not 0 < args.duration <= 3600:
        ap.error("--duration must be in (0, 3600]")
    todo = cells(args.matrix, args.profile, args.stall_at)
    if args.only:
        keys = [k.strip() for k in args.only.split(",")]
        todo = [c for c in todo if any(k in c[0] for k in keys)]
    if args.profile == "test" and args.matrix in ("stall", "all") and args.stall_at + 10 + 2 + 3 > args.duration:
        ap.error("--profile test: the second stall (at --stall-at + 10 s, 2 s) must end 3 s before --duration")
    out = args.out or f"/tmp/kite_fault_matrix_{os.getpid()}"
    os.makedirs(out, exist_ok=True)
    rows = []
    print(f"fault matrix: {len(todo)} cells x {len(seeds)} seeds x {args.duration:g} s -> {out}", flush=True)
    for seed in seeds:
        for name, extra, asserted in todo:
            tag = name.replace(" ", "_").replace("%", "pct").replace("+", "_")
            r = fly(args, name, extra, seed, os.path.join(out, f"{tag}_seed{seed}"))
            r["asserted"] = asserted
            rows.append(r)
            print(f"  {name} seed {seed}: rc {r['rc']}, crashed {r['crashed']}, completed {r['completed']}, "
                  f"min elevation {fmt(r['min_elevation_rad'], '.3f')}, path error {fmt(r['path_error_rms_rad'], '.4f')}, "
                  f"modes {r['steering_modes']}", flush=True)
    print()
    print_table(rows)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"bin": args.bin, "duration_s": args.duration, "stall_at_s": args.stall_at,
                       "seeds": seeds, "profile": args.profile, "kite_run_args": passthrough,
                       "rows": rows}, f, indent=2)
            f.write("\n")
    bad = [r for r in rows if r["asserted"] and (r["crashed"] or not r["completed"])]
    if args.assert_no_crash and bad:
        print(f"\n{len(bad)} asserted cell(s) crashed or did not complete: " +
              ", ".join(f"{r['cell']} (seed {r['seed']})" for r in bad), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
