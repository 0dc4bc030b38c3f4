#!/bin/bash
# Secured vs unsecured flights, interleaved (docs/security.md "Measured cost"):
#   tests/netns/run_in_netns.sh bench/security/secure_ab.sh BUILD/bin SOURCE_DIR PAIRS SECONDS OUTDIR
# Per run: deploy/kite-run's summary.json (latency measurement -> steering/command p50/p99,
# CPU per service) and the discovery time of a late subscriber (security_probe dump-state
# started 8 s into the flight: participant creation to its first kite/state sample).
# PROBE_S (default 4): how long the late subscriber waits. Prints one line per run.
# Bounded: PAIRS x 2 flights.
set -u
BIN=$1; SRC=$2; PAIRS=${3:-3}; SECS=${4:-30}; OUT=${5:-$(mktemp -d)}
mkdir -p "$OUT"
KS="$OUT/keystore"
[ -d "$KS/public" ] || python3 "$SRC/deploy/security/kite-keystore" init "$KS" --bin "$BIN" \
  --test-identity security_probe >/dev/null
for i in $(seq 1 "$PAIRS"); do
  for mode in secured insecure; do
    d="$OUT/$mode-$i"
    dom=$((RANDOM % 150 + 20))
    if [ $mode = secured ]; then sec=(--keystore "$KS"); probe=(--keystore "$KS" --identity security_probe)
    else sec=(--insecure); probe=(); fi
    (sleep 8; "$BIN/security_probe" dump-state --domain $dom --seconds "${PROBE_S:-4}" "${probe[@]}" \
      >/dev/null 2>"$d.probe") &
    python3 "$SRC/deploy/kite-run" --duration "$SECS" --domain-id $dom --out "$d" --bin "$BIN" \
      --quiet "${sec[@]}" 2>/dev/null
    wait
    python3 - "$d/summary.json" "$d.probe" $mode <<'PY'
import json, re, sys
s = json.load(open(sys.argv[1])); p = open(sys.argv[2]).read()
m = re.search(r"first kite/state sample ([0-9.]+) ms", p)
cpu = s["cpu_s"]
print(f"{sys.argv[3]:9s} completed {s['completed']} crashed {s['crashed']} p50 {s['latency_us']['p50']:.0f} us "
      f"p99 {s['latency_us']['p99']:.0f} us pe_rms {s['path_error_rms_rad']:.4f} discovery "
      f"{m.group(1) if m else 'none'} ms cpu " + " ".join(f"{k}={v:.2f}" for k, v in sorted(cpu.items()) if v is not None))
PY
  done
done | tee "$OUT/series.txt"
