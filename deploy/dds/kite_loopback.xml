<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The project DDS profile as XML, for external tools (fastdds CLI, fast-discovery-server,
  Fast DDS based viewers):
    SKIP_DEFAULT_XML_FILE=1 FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/kite_loopback.xml <tool>
  It is the same profile that common/dds/participant.cpp builds in code (the services never
  read this file): builtin transports off, UDPv4 whitelisted to 127.0.0.1 (no SHM: a killed
  process can leave its mutexes locked, docs/dds.md), unicast
  metatraffic and initial peers on 127.0.0.1 only (hence no multicast locator),
  maxInitialPeersRange 32, participant lease 3 s / announcement 1 s.
  Checked by common/dds/test/qos_check_test.cpp (loaded with the library, QoS checked in
  code: the 2.9.1 XSD does not match its parser, do not validate against it).
  Multi-host / namespace deployments: add the namespace addresses to interfaceWhiteList,
  metatrafficUnicastLocatorList and initialPeersList, exactly as dds.allowed_addresses.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>kite_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="kite_loopback" is_default_profile="true">
      <rtps>
        <name>kite_tool</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>kite_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- A discovery server on 127.0.0.1:11811 with server id 0, for
         `fastdds discovery -x deploy/dds/kite_loopback.xml` style use; clients set
         dds.discovery_server.enabled = true. -->
    <participant profile_name="kite_discovery_server">
      <rtps>
        <name>kite_discovery_server</name>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>kite_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration>
              <sec>3</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
                <port>11811</port>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
