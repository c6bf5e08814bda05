<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- Cyclone DDS on loopback only: 127.0.0.1, no multicast, unicast discovery to the local
     peer. ParticipantIndex "auto" gives each participant its own unicast port, without
     which discovery over loopback without multicast fails. Used by sim/loopback.sh and the
     integration tests through CYCLONEDDS_URI=file://…/cyclonedds-loopback.xml. -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
