# Host map of the two-host system test (tests/multihost/two_hosts_system.sh): the 100 Hz
# critical path (sim, acquisition, estimator, tracking loop) on A, planner, MPC and the
# observer (kite-monitor) on B. Addresses of the namespaces the test creates.
name: two_hosts_system_test
dds:
  domain_id: 0
  discovery: initial_peers
hosts:
  A:
    addresses: [10.231.0.1]
    services: [kite_sim, sensor_acquisition, estimator, tracking_loop]
  B:
    addresses: [10.231.0.2]
    services: [path_planner, mpc_guidance, monitor]
