<?xml version="1.0" encoding="UTF-8"?>
<!--
  The profile of a discovery server process itself, for the rig's discovery-server profile
  (mwd_discovery_server.xml, or mwd-profile.sh server): the N-th server is
    fast-discovery-server -x mwd_server.xml -i N -l ADDR -p PORT
  (its id, address and port from the command line). Its UDPv4 transport sends at most 1200 bytes a
  datagram, as every participant of the rig's profiles does and expects: they read no more of a
  datagram than that, so a larger one from a server with Fast DDS's default transport (64 KB)
  would be cut short at their end (docs/RIG.md, "A cut cable, loss, a slow link").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mwd_udpv4</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxMessageSize>1200</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>

    <!-- fast-discovery-server takes the default profile; with -x it needs SERVER said here -->
    <participant profile_name="mwd_discovery_server" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
        </builtin>
        <userTransports><transport_id>mwd_udpv4</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
