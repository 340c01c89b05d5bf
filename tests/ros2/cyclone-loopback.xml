<?xml version="1.0" encoding="UTF-8" ?>
<!-- Cyclone DDS as the ROS 2 wire test's second vendor: on the loopback interface only, no multicast,
     discovering by unicast on 127.0.0.1. With a participant index of its own, Cyclone takes the ports
     of an RTPS participant id, as Fast DDS's local profile does (deploy/qos/local.xml), so each finds
     the other among the peers it probes: ids 0..119 on either side. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
