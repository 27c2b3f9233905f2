<?xml version="1.0" encoding="UTF-8"?>
<!-- Loopback-only Cyclone DDS config of spg: used by the default spgd config, the demo and the
     tests. Traffic never leaves 127.0.0.1: one interface, no multicast, unicast discovery to the
     local peer. Tests write per-test copies of this file with their own discovery Tag. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Unicast discovery probes the ports of indices 0..Max on the peer: room for the daemon,
           several subscribers and parallel tests on one machine. -->
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
