<?xml version="1.0" encoding="UTF-8" ?>
<!-- deformguide QoS profile "local": every process on one host (desktop emulation, tests).
     Data over shared memory; discovery by unicast on 127.0.0.1 only, never multicast, so nothing
     leaves the machine. Participants find each other through the initial peers 127.0.0.1 on the
     ports of participant ids 0..119 (maxInitialPeersRange), enough for 100+ processes. Not more:
     a domain's ports are 7400 + 250 domain + 10 + 2 id (+1), so ids from 120 on are the next
     domain's first participants, and with 128 a mission on domain d was heard on domain d+1 (two
     ctest cases side by side mixed their drones). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>dg_local_shm</transport_id>
      <type>SHM</type>
      <segment_size>2097152</segment_size>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>dg_local_udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      <maxInitialPeersRange>120</maxInitialPeersRange>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="dg_local">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>dg_local_shm</transport_id>
        <transport_id>dg_local_udp</transport_id>
      </userTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>3</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
        <metatrafficUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>

  <data_writer profile_name="dg_writer_local">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
