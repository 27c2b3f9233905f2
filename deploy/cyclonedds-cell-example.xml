<?xml version="1.0" encoding="UTF-8"?>
<!-- EXAMPLE ONLY: a Cyclone DDS config for spgd on a real robot cell network. It is not used by
     the default config, the demo or the tests (they use cyclonedds-loopback.xml). Copy it, then
     replace the example values: 192.168.10.0/24 is an example cell subnet and 127.0.0.1 in the
     loopback config is what this file replaces. See docs/telemetry.md. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <!-- The NIC on the cell network (example address of this host, replace it). -->
        <NetworkInterface address="192.168.10.21"/>
      </Interfaces>
      <!-- Multicast discovery is fine on a dedicated cell switch; set to false and list every
           host under Peers where multicast is filtered. -->
      <AllowMulticast>spdp</AllowMulticast>
      <!-- Below the usual 1500-byte Ethernet MTU minus headers: profiles fragment cleanly. -->
      <MaxMessageSize>1400B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <!-- The cell controller and the monitoring host (example addresses, replace them). -->
        <Peer address="192.168.10.1"/>
        <Peer address="192.168.10.30"/>
      </Peers>
      <!-- Keeps two cells on one network apart (example tag, replace it). -->
      <Tag>cell-A</Tag>
    </Discovery>
  </Domain>
</CycloneDDS>
