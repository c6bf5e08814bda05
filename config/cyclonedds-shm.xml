<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- Cyclone DDS on loopback with its shared-memory transport (iceoryx) enabled: what
     `sim/loopback.sh --shm` uses. Discovery, commands, health and events stay on 127.0.0.1
     as in cyclonedds-loopback.xml; the samples and torques go through shared memory when
     both sides set [dds] shared_memory = true (no deadline QoS on them). Needs the
     iox-roudi daemon: sim/with-roudi.sh starts a private one. -->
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
    <SharedMemory>
      <Enable>true</Enable>
      <LogLevel>warn</LogLevel>
    </SharedMemory>
  </Domain>
</CycloneDDS>
