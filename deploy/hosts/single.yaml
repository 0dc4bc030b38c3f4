# Host map: the whole ground station on one computer, DDS on loopback only.
# Rendered per host by deploy/hosts/render.py (see docs/deployment.md).
name: single
dds:
  domain_id: 0
  discovery: initial_peers       # initial_peers | discovery_server
hosts:
  station:
    addresses: [127.0.0.1]       # this host's own DDS addresses
    services: [kite_sim, sensor_acquisition, estimator, path_planner, mpc_guidance,
               tracking_loop, recorder]
