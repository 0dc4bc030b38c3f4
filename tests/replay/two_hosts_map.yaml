# Host map of tests/replay/two_hosts_record.sh: kite-replay on host A publishes a
# recording, kite-recorder on host B records it across the veth (tests/multihost/netns_pair.sh
# builds the two namespaces with these addresses).
name: replay_two_hosts_test
dds:
  domain_id: 0
  discovery: initial_peers
hosts:
  A:
    addresses: [10.231.0.1]
    services: [replay]
  B:
    addresses: [10.231.0.2]
    services: [recorder]
