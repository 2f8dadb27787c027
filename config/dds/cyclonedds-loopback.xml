<?xml version="1.0" encoding="UTF-8"?>
<!-- Surefoot's default Cyclone DDS configuration: loopback only, unicast discovery.
     Nothing reaches a network unless a deployment names its interface
     (systemd/surefootd.env: CYCLONEDDS_URI). ParticipantIndex auto with up to 20 participants:
     with "lo" alone and no index settings only 9 participants fit on one host. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
