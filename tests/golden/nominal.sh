#!/bin/sh
# tests/golden/nominal.sh KITE_MCAP RECORDING
#
# Is RECORDING a valid golden reference (refresh.sh)? A lockstep replay answers every input,
# so the live services must have answered every input too, and the golden replay of
# mpc_guidance does not feed steering/command (GuidanceCore header: only FALLBACK / FAULT /
# STARTING after the tracking loop's first NORMAL one would change the guidance's history):
#  - every kite/state between the first and the last guidance/heading_command has exactly
#    one heading command with its header seq (the live MPC skipped no state);
#  - every kite/measurement between the first and the last kite/state has one kite/state;
#  - no steering/command with a mode other than NORMAL after the first NORMAL one whose
#    header is that of a recorded kite/state (seq and stamp within Ts/2: the ones
#    GuidanceCore would apply).
# Exit 0 nominal, 1 not (the reason on stderr).
set -eu
"$1" cat "$2" --topic kite/state --topic kite/measurement --topic guidance/heading_command \
  --topic steering/command | python3 -c '
import json, sys
seqs = {"kite/state": [], "kite/measurement": [], "guidance/heading_command": []}
steer = []
stamp = {}
for line in sys.stdin:
    m = json.loads(line)
    d = m["data"]
    if m["topic"] == "steering/command":
        steer.append((d["header"]["seq"], d["header"]["stamp_ns"], d["mode"]))
    else:
        seqs[m["topic"]].append(d["header"]["seq"])
        if m["topic"] == "kite/state":
            stamp[d["header"]["seq"]] = d["header"]["stamp_ns"]
bad = []
def covered(inputs, outputs, what):
    if not outputs:
        bad.append("no " + what)
        return
    lo, hi = min(outputs), max(outputs)
    out = {}
    for s in outputs:
        out[s] = out.get(s, 0) + 1
    miss = [s for s in inputs if lo <= s <= hi and out.get(s, 0) != 1]
    if miss:
        bad.append("%d inputs of %s without exactly one output (first seq %d)" % (len(miss), what, miss[0]))
covered(seqs["kite/state"], seqs["guidance/heading_command"], "guidance/heading_command")
covered(seqs["kite/measurement"], seqs["kite/state"], "kite/state")
normal = False
late = []
for s, st, mode in steer:
    if mode == 0:
        normal = True
    elif normal and s in stamp and abs(st - stamp[s]) <= 5000000:
        late.append(s)  # the core drops reports whose stamp is not the state stamp (a FAULT
                        # sample carries the stale seq with the current stamp)
if late:
    bad.append("%d steering/command not NORMAL after the first NORMAL (first seq %d)" % (len(late), late[0]))
for b in bad:
    print("nominal: " + b, file=sys.stderr)
print("nominal: %d states, %d heading commands, %d steering commands: %s" % (
    len(seqs["kite/state"]), len(seqs["guidance/heading_command"]), len(steer), "not nominal" if bad else "ok"))
sys.exit(1 if bad else 0)
'
