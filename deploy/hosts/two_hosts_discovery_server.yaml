# Host map: the two namespace hosts of two_hosts_netns.yaml, discovery through a Fast DDS
# discovery server on host A (deploy/discovery/kite-discovery-server) instead of initial
# peers. The recorder becomes a SUPER_CLIENT (it must see every topic).
name: two_hosts_discovery_server
dds:
  domain_id: 0
  discovery: discovery_server
  discovery_server:
    host: A                      # runs deploy/discovery/kite-discovery-server there
    address: 10.231.0.1          # one of host A's addresses
    port: 11811
    server_id: 0
  super_clients: [recorder]
hosts:
  A:
    addresses: [10.231.0.1]
    services: [kite_sim, sensor_acquisition, estimator, tracking_loop]
  B:
    addresses: [10.231.0.2]
    services: [path_planner, mpc_guidance, recorder]
