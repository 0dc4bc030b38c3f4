# Host map of the two-host standby test (tests/multihost/two_hosts_system.sh ... standby):
# the 100 Hz critical path and the observer on A, the planner and the MPC owner on B; the
# test starts a hot standby of the MPC on A with A's settings (a service runs on one host in
# a map: render.py). Addresses of the namespaces the test creates.
name: two_hosts_standby_test
dds:
  domain_id: 0
  discovery: initial_peers
hosts:
  A:
    addresses: [10.231.0.1]
    services: [kite_sim, sensor_acquisition, estimator, tracking_loop, monitor]
  B:
    addresses: [10.231.0.2]
    services: [path_planner, mpc_guidance]
