#!/usr/bin/env python3
"""render_test.py SOURCE_DIR [BIN_DIR]: every shipped host map renders for every host, and bad
maps are refused with exit 2 and a message naming the key (deploy/hosts/render.py). With
BIN_DIR holding kite-version, every rendered overlay is also loaded by the services' config
loader (--overlay ... --check-config): the `dds` section it writes is the one they bind."""
import contextlib
import glob
import importlib.util
import io
import os
import subprocess
import sys
import tempfile

SRC = sys.argv[1]
KITE_VERSION = os.path.join(sys.argv[2], "kite-version") if len(sys.argv) > 2 else ""
if KITE_VERSION and not os.access(KITE_VERSION, os.X_OK):
    print(f"note: {KITE_VERSION} not built: overlays not checked by the config loader")
    KITE_VERSION = ""
checked = 0
RENDER = os.path.join(SRC, "deploy", "hosts", "render.py")
fails = []
_spec = importlib.util.spec_from_file_location("render", RENDER)
render = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(render)


def run(*args):
    """render.py's main() in this process (a subprocess per call is slow on a loaded VM)."""
    out, err = io.StringIO(), io.StringIO()
    saved = sys.argv
    sys.argv = [RENDER, *args]
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = render.main()
    except SystemExit as e:
        rc = e.code if isinstance(e.code, int) else 2
    finally:
        sys.argv = saved
    return rc, out.getvalue(), err.getvalue()


def expect(cond, what):
    if not cond:
        fails.append(what)
        print("FAIL:", what)


import yaml  # noqa: E402

maps = sorted(glob.glob(os.path.join(SRC, "deploy", "hosts", "*.yaml")))
expect(len(maps) >= 3, f"expected >= 3 host maps, found {len(maps)}")
for m in maps:
    rc, out, err = run(m, "--check")
    expect(rc == 0, f"{m}: --check exit {rc}: {err}")
    doc = yaml.safe_load(open(m))
    all_addr = [a for h in doc["hosts"].values() for a in h["addresses"]]
    if doc.get("dds", {}).get("loopback", True) and "127.0.0.1" not in all_addr:
        all_addr.insert(0, "127.0.0.1")
    placed = []
    for host, h in doc["hosts"].items():
        rc, out, err = run(m, host)
        expect(rc == 0, f"{m} {host}: exit {rc}: {err}")
        lines = [ln for ln in out.splitlines() if ln]
        expect([ln.split()[0] for ln in lines] == h["services"], f"{m} {host}: services {lines}")
        for ln in lines:
            # The same whitelist on every host: the union of all host addresses.
            expect(f"dds.allowed_addresses=[{', '.join(all_addr)}]" in ln, f"{m} {host}: {ln}")
        placed += h["services"]
        with tempfile.TemporaryDirectory() as d:
            rc, _, err = run(m, host, "--out-dir", d)
            expect(rc == 0, f"{m} {host} --out-dir: {err}")
            for s in h["services"]:
                ov = yaml.safe_load(open(os.path.join(d, s + ".yaml")))
                expect(ov["dds"]["allowed_addresses"] == all_addr, f"{m} {host} {s}: overlay {ov}")
                ds = ov["dds"].get("discovery_server")
                if doc["dds"].get("discovery") == "discovery_server":
                    expect(ds and ds["enabled"] and ds["super_client"] == (s in doc["dds"].get("super_clients", [])),
                           f"{m} {host} {s}: discovery_server {ds}")
                    expect(ds["address"] in all_addr, f"{m}: server address not allowed")
                else:
                    expect(ds is None, f"{m} {host} {s}: unexpected discovery_server")
                if KITE_VERSION:
                    p = subprocess.run([KITE_VERSION, "--config", os.path.join(SRC, "config", "default.yaml"),
                                        "--overlay", os.path.join(d, s + ".yaml"), "--check-config"],
                                       capture_output=True, text=True, timeout=30)
                    want = f"dds.allowed_addresses: [{', '.join(all_addr)}]"
                    expect(p.returncode == 0 and want in p.stdout,
                           f"{m} {host} {s}: config loader: exit {p.returncode} {p.stderr.strip()[-300:]}")
                    checked += 1
            expect(open(os.path.join(d, "addresses")).read().split() == h["addresses"], f"{m} {host}: addresses")
            env = open(os.path.join(d, "discovery-server.env")).read()
            on_host = doc["dds"].get("discovery_server", {}).get("host") == host
            expect(bool(env) == on_host, f"{m} {host}: discovery-server.env '{env}'")
    expect(len(placed) == len(set(placed)), f"{m}: a service on two hosts")

# dds.loopback: false keeps the list to the host addresses.
with tempfile.TemporaryDirectory() as d:
    p = os.path.join(d, "noloop.yaml")
    open(p, "w").write("dds: {loopback: false}\nhosts: {a: {addresses: [10.0.0.1], services: [estimator]}, "
                       "b: {addresses: [10.0.0.2]}}\n")
    rc, out, err = run(p, "a")
    expect(rc == 0 and "dds.allowed_addresses=[10.0.0.1, 10.0.0.2]" in out, f"loopback false: {rc} {out} {err}")

# Refusals: each bad map -> exit 2 and the named culprit in the message.
BAD = {
    "0.0.0.0": "hosts: {a: {addresses: [0.0.0.0], services: [estimator]}}",
    "224.1.2.3": "hosts: {a: {addresses: [224.1.2.3], services: [estimator]}}",
    "loopback address 127.0.0.1": "hosts: {a: {addresses: [127.0.0.1]}, b: {addresses: [10.231.0.2]}}",
    "already an address": "hosts: {a: {addresses: [10.231.0.1]}, b: {addresses: [10.231.0.1]}}",
    "is on host a and on host b": "hosts: {a: {addresses: [10.0.0.1], services: [estimator]}, "
                                   "b: {addresses: [10.0.0.2], services: [estimator]}}",
    "must share a host": "hosts: {a: {addresses: [10.0.0.1], services: [kite_sim]}, "
                         "b: {addresses: [10.0.0.2], services: [sensor_acquisition]}}",
    "unknown service 'estimater'": "hosts: {a: {addresses: [10.0.0.1], services: [estimater]}}",
    "dds.discovery_server.address": "dds: {discovery: discovery_server, discovery_server: {host: a, "
                                    "address: 10.0.0.9}}\nhosts: {a: {addresses: [10.0.0.1]}}",
    "dds.domain_id": "dds: {domain_id: 300}\nhosts: {a: {addresses: [10.0.0.1]}}",
    "dds.loopback": "dds: {loopback: maybe}\nhosts: {a: {addresses: [10.0.0.1]}}",
    "hosts.a.adresses": "hosts: {a: {adresses: [10.0.0.1]}}",
}
with tempfile.TemporaryDirectory() as d:
    for culprit, text in BAD.items():
        p = os.path.join(d, "bad.yaml")
        open(p, "w").write(text + "\n")
        rc, out, err = run(p, "a")
        expect(rc == 2 and culprit in err, f"bad map ({culprit}): exit {rc}, '{err.strip()}'")
    rc, _, err = run(maps[0], "nohost")
    expect(rc == 2 and "nohost" in err, f"unknown host: exit {rc} {err}")
# Once as a real process (shebang, exit code).
p = subprocess.run([RENDER, maps[0], "--check"], capture_output=True, text=True, timeout=20)
expect(p.returncode == 0, f"render.py as a process: exit {p.returncode} {p.stderr}")
print("FAIL" if fails else "PASS", f"({len(maps)} maps, {checked} overlays loaded by the config loader)")
sys.exit(1 if fails else 0)
