<?xml version="1.0" encoding="UTF-8" ?>
<!-- deformguide QoS profile "5g": drones and a ground station over a cellular link. No multicast
     (carriers drop it): every participant is a client of a Fast DDS discovery server, whose address
     comes from ROS_DISCOVERY_SERVER (e.g. "10.0.0.1:11811"; the systemd units read it from
     /etc/deformguide/deformguide.env; start the server with `fast-discovery-server -i 0 -l ADDRESS
     -p 11811`, or dg-discovery.service). Fast DDS turns a participant into a client only when that
     variable is set, so common/dds refuses this profile without it (else: multicast discovery). Heartbeats every 50 ms
     instead of 3 s so a lost sample is repaired within one round trip of a 25 ms link; 4 MiB socket
     buffers; UDP datagrams under a 1400 B path MTU so the carrier never fragments. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>dg_5g_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <maxMessageSize>1400</maxMessageSize>
      <non_blocking_send>true</non_blocking_send>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="dg_5g">
    <rtps>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports>
        <transport_id>dg_5g_udp</transport_id>
      </userTransports>
      <sendSocketBufferSize>4194304</sendSocketBufferSize>
      <listenSocketBufferSize>4194304</listenSocketBufferSize>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>5</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>

  <data_writer profile_name="dg_writer_5g">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      <nackResponseDelay><sec>0</sec><nanosec>5000000</nanosec></nackResponseDelay>
    </times>
  </data_writer>
  <data_reader profile_name="dg_reader_5g">
    <times>
      <heartbeatResponseDelay><sec>0</sec><nanosec>5000000</nanosec></heartbeatResponseDelay>
    </times>
  </data_reader>
</profiles>
