# Host map: two ground-station computers, as the multi-host test builds them: network
# namespaces A and B joined by a veth pair, addresses of the test subnet 10.231.0.0/30
# that exists only inside those namespaces (tests/multihost/two_hosts.sh). On real
# computers replace the addresses by those of the station's private control network.
#
# Whitelisting rule (Fast DDS 2.9, DDS-NOTES): every participant that talks to another
# uses the same whitelist, so every host gets dds.allowed_addresses = 127.0.0.1 + the
# union of all host addresses, in map order; Fast DDS binds only the ones local to the
# host (the others are its initial peers / discovery targets). Loopback stays in the
# list for the sensor link (UDP on 127.0.0.1 in sensor_acquisition, whose sockets the
# participant factory checks) and local tools; `dds.loopback: false` drops it.
name: two_hosts_netns
dds:
  domain_id: 0
  discovery: initial_peers
hosts:
  A:
    addresses: [10.231.0.1]
    services: [kite_sim, sensor_acquisition, estimator, tracking_loop]
  B:
    addresses: [10.231.0.2]
    services: [path_planner, mpc_guidance, recorder]
