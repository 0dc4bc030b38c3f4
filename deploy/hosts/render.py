#!/usr/bin/env python3
"""render.py: the DDS settings of one host of a host map, for the services on that host.

  deploy/hosts/render.py HOSTMAP HOST                      # --set lines, one per service
  deploy/hosts/render.py HOSTMAP HOST --format overlay --service NAME   # overlay YAML
  deploy/hosts/render.py HOSTMAP HOST --out-dir DIR        # DIR/<service>.yaml, services,
                                                           # addresses, discovery-server.env
  deploy/hosts/render.py HOSTMAP HOST --format services    # service names, one a line
  deploy/hosts/render.py HOSTMAP HOST --format discovery-server   # its command, if here
  deploy/hosts/render.py HOSTMAP --check                   # validate the map only

The keys are those of kite::dds::DdsSettings (common/dds/settings.hpp) under a `dds`
config section: dds.domain_id, dds.allowed_addresses, dds.discovery_server.{enabled,
address, port, server_id, super_client}. Rules applied (docs/deployment.md):
- every participant that talks to another uses the same whitelist (Fast DDS 2.9), so
  every host gets allowed_addresses = 127.0.0.1 (unless dds.loopback: false) + the union
  of all host addresses in map order; Fast DDS binds the local ones (and loopback) and
  uses the others as initial peers. Loopback is needed by the processes that hold a UDP
  socket on 127.0.0.1 (the sensor link: the participant factory checks every socket of
  the process) and by local tools;
- hosts.*.addresses of a multi-host map are the hosts' network addresses, not loopback;
- addresses: unicast IPv4 (no 0.0.0.0, multicast, broadcast, names), unique per host;
- a service runs on exactly one host; kite_sim and sensor_acquisition share one (their
  sensor link is UDP on loopback); the discovery server address belongs to its host;
- discovery_server mode: every service is a CLIENT, those in super_clients SUPER_CLIENT.
DDS Security (docs/security.md) is on in every overlay: dds.security.enabled = true and
dds.security.keystore = --keystore (default /etc/kite/keystore: the copy of the keystore's
hosts/HOST directory written by `deploy/security/kite-keystore init DIR --hosts HOSTMAP`,
which holds only that host's private keys). --insecure renders dds.security.enabled = false
(an explicit choice; every service logs it).
Exit 0, or 2 with a message naming the key on a bad map or host.
"""
import argparse
import ipaddress
import os
import sys

import yaml

KNOWN_SERVICES = ["kite_sim", "sensor_acquisition", "estimator", "path_planner", "mpc_guidance",
                  "tracking_loop", "recorder", "replay", "monitor"]


class MapError(Exception):
    pass


def bindable(a):
    try:
        ip = ipaddress.IPv4Address(a)
    except (ValueError, TypeError):
        return False
    return not (ip.is_unspecified or ip.is_multicast or str(ip) == "255.255.255.255") and str(ip) == a


def load(path):
    try:
        with open(path) as f:
            m = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise MapError(f"{path}: {e}")
    if not isinstance(m, dict) or not isinstance(m.get("hosts"), dict) or not m["hosts"]:
        raise MapError(f"{path}: 'hosts' must be a non-empty mapping of host name -> host")
    for k in m:
        if k not in ("name", "dds", "hosts"):
            raise MapError(f"{path}: unknown key '{k}' (allowed: name, dds, hosts)")
    dds = m.get("dds") or {}
    for k in dds:
        if k not in ("domain_id", "discovery", "discovery_server", "super_clients", "loopback"):
            raise MapError(f"{path}: unknown key 'dds.{k}'")
    domain = dds.get("domain_id", 0)
    if not isinstance(domain, int) or not 0 <= domain <= 232:
        raise MapError(f"{path}: dds.domain_id = {domain!r}: allowed range 0..232")
    mode = dds.get("discovery", "initial_peers")
    if mode not in ("initial_peers", "discovery_server"):
        raise MapError(f"{path}: dds.discovery = {mode!r}: allowed initial_peers, discovery_server")
    seen_addr, seen_svc, union = {}, {}, []
    for h, host in m["hosts"].items():
        if not isinstance(host, dict):
            raise MapError(f"{path}: hosts.{h} must be a mapping")
        for k in host:
            if k not in ("addresses", "services"):
                raise MapError(f"{path}: unknown key 'hosts.{h}.{k}' (allowed: addresses, services)")
        addrs = host.get("addresses")
        if not isinstance(addrs, list) or not addrs:
            raise MapError(f"{path}: hosts.{h}.addresses must be a non-empty list of IPv4 addresses")
        for a in addrs:
            if not bindable(a):
                raise MapError(f"{path}: hosts.{h}.addresses: '{a}' is not a unicast IPv4 address "
                               "(0.0.0.0, multicast, broadcast and names are refused)")
            if a in seen_addr:
                raise MapError(f"{path}: hosts.{h}.addresses: '{a}' is already an address of host {seen_addr[a]}")
            seen_addr[a] = h
            union.append(a)
        for s in host.get("services") or []:
            if s not in KNOWN_SERVICES:
                raise MapError(f"{path}: hosts.{h}.services: unknown service '{s}' "
                               f"(known: {', '.join(KNOWN_SERVICES)})")
            if s in seen_svc:
                raise MapError(f"{path}: service '{s}' is on host {seen_svc[s]} and on host {h}")
            seen_svc[s] = h
    if "kite_sim" in seen_svc and "sensor_acquisition" in seen_svc and \
            seen_svc["kite_sim"] != seen_svc["sensor_acquisition"]:
        raise MapError(f"{path}: kite_sim (host {seen_svc['kite_sim']}) and sensor_acquisition (host "
                       f"{seen_svc['sensor_acquisition']}) must share a host: the sensor link is UDP on loopback")
    loop = [a for a in union if ipaddress.IPv4Address(a).is_loopback]
    if loop and len(m["hosts"]) > 1:
        raise MapError(f"{path}: loopback address {loop[0]} in a multi-host map: use each host's "
                       "own network address (a loopback locator would make peers talk to themselves)")
    loopback = dds.get("loopback", True)
    if not isinstance(loopback, bool):
        raise MapError(f"{path}: dds.loopback = {loopback!r}: true or false")
    if loopback and "127.0.0.1" not in union:
        union.insert(0, "127.0.0.1")
    ds = None
    if mode == "discovery_server":
        ds = dds.get("discovery_server") or {}
        for k in ds:
            if k not in ("host", "address", "port", "server_id"):
                raise MapError(f"{path}: unknown key 'dds.discovery_server.{k}'")
        if ds.get("host") not in m["hosts"]:
            raise MapError(f"{path}: dds.discovery_server.host = {ds.get('host')!r}: not a host of the map")
        if ds.get("address") not in (m["hosts"][ds["host"]]["addresses"]):
            raise MapError(f"{path}: dds.discovery_server.address = {ds.get('address')!r}: must be one "
                           f"of host {ds['host']}'s addresses")
        port = ds.get("port", 11811)
        if not isinstance(port, int) or not 1024 <= port <= 65535:
            raise MapError(f"{path}: dds.discovery_server.port = {port!r}: allowed range 1024..65535")
        sid = ds.get("server_id", 0)
        if not isinstance(sid, int) or not 0 <= sid <= 255:
            raise MapError(f"{path}: dds.discovery_server.server_id = {sid!r}: allowed range 0..255")
        ds = {"host": ds["host"], "address": ds["address"], "port": port, "server_id": sid}
    supers = dds.get("super_clients") or []
    for s in supers:
        if s not in KNOWN_SERVICES:
            raise MapError(f"{path}: dds.super_clients: unknown service '{s}'")
    return {"name": m.get("name", os.path.basename(path)), "domain_id": domain, "mode": mode,
            "ds": ds, "supers": supers, "hosts": m["hosts"], "allowed": union}


SECURITY = {"enabled": True, "keystore": "/etc/kite/keystore"}  # set by main() from the options


def settings_for(hm, service):
    """The dds section (nested dict, DdsSettings field names) of one service."""
    d = {"domain_id": hm["domain_id"], "allowed_addresses": list(hm["allowed"])}
    if hm["mode"] == "discovery_server":
        ds = hm["ds"]
        d["discovery_server"] = {"enabled": True, "address": ds["address"], "port": ds["port"],
                                 "server_id": ds["server_id"], "super_client": service in hm["supers"]}
    d["security"] = dict(SECURITY) if SECURITY["enabled"] else {"enabled": False}
    return d


def flatten(prefix, d):
    for k, v in d.items():
        key = f"{prefix}.{k}"
        if isinstance(v, dict):
            yield from flatten(key, v)
        elif isinstance(v, list):
            yield key, "[" + ", ".join(str(x) for x in v) + "]"
        elif isinstance(v, bool):
            yield key, "true" if v else "false"
        else:
            yield key, str(v)


def set_args(hm, service):
    return [f"--set '{k[1:]}={v}'" for k, v in flatten("", {"dds": settings_for(hm, service)})]


def overlay(hm, host, service):
    head = (f"# Generated by deploy/hosts/render.py from host map '{hm['name']}', host {host}, "
            f"service {service}.\n# DDS whitelist = all host addresses of the map (same on every host).\n")
    return head + yaml.safe_dump({"dds": settings_for(hm, service)}, sort_keys=False, default_flow_style=None)


def discovery_cmd(hm, host):
    ds = hm["ds"]
    if ds is None or ds["host"] != host:
        return None
    return (f"deploy/discovery/kite-discovery-server --listen {ds['address']} --port {ds['port']} "
            f"--id {ds['server_id']} --allowed {','.join(hm['allowed'])}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("hostmap")
    ap.add_argument("host", nargs="?")
    ap.add_argument("--format", choices=["sets", "overlay", "services", "discovery-server"], default="sets")
    ap.add_argument("--service", help="only this service (required for --format overlay)")
    ap.add_argument("--out-dir", help="write <service>.yaml overlays and a 'services' file here")
    ap.add_argument("--check", action="store_true", help="validate the map and exit")
    ap.add_argument("--keystore", default="/etc/kite/keystore",
                    help="this host's DDS Security keystore (kite-keystore init DIR --hosts MAP: DIR/hosts/HOST)")
    ap.add_argument("--insecure", action="store_true", help="render dds.security.enabled = false")
    a = ap.parse_args()
    SECURITY.update({"enabled": not a.insecure, "keystore": os.path.abspath(a.keystore)})
    try:
        hm = load(a.hostmap)
        if a.check:
            print(f"{hm['name']}: ok ({len(hm['hosts'])} hosts, allowed {','.join(hm['allowed'])})")
            return 0
        if a.host not in hm["hosts"]:
            raise MapError(f"{a.hostmap}: no host '{a.host}' (hosts: {', '.join(hm['hosts'])})")
        services = list(hm["hosts"][a.host].get("services") or [])
        if a.service:
            if a.service not in services:
                raise MapError(f"{a.hostmap}: service '{a.service}' is not on host {a.host} "
                               f"(there: {', '.join(services) or 'none'})")
            services = [a.service]
    except MapError as e:
        print(f"render.py: {e}", file=sys.stderr)
        return 2
    if a.out_dir:
        os.makedirs(a.out_dir, exist_ok=True)
        for s in services:
            with open(os.path.join(a.out_dir, s + ".yaml"), "w") as f:
                f.write(overlay(hm, a.host, s))
        with open(os.path.join(a.out_dir, "services"), "w") as f:
            f.write("".join(s + "\n" for s in services))
        with open(os.path.join(a.out_dir, "addresses"), "w") as f:
            f.write("".join(x + "\n" for x in hm["hosts"][a.host]["addresses"]))
        cmd = discovery_cmd(hm, a.host)
        with open(os.path.join(a.out_dir, "discovery-server.env"), "w") as f:
            # For kite-discovery-server.service; empty (unit skipped) on the other hosts.
            f.write(f'KITE_DS_ARGS="{cmd.split(" ", 1)[1]}"\n' if cmd else "")
        return 0
    if a.format == "services":
        print("\n".join(services))
    elif a.format == "discovery-server":
        cmd = discovery_cmd(hm, a.host)
        if cmd:
            print(cmd)
    elif a.format == "overlay":
        if not a.service:
            print("render.py: --format overlay needs --service", file=sys.stderr)
            return 2
        sys.stdout.write(overlay(hm, a.host, a.service))
    else:
        for s in services:
            print(s + " " + " ".join(set_args(hm, s)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
