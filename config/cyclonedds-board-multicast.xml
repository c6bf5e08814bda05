<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- Cyclone DDS 0.10.2 for a board on a network with multicast: participant discovery (SPDP)
     by multicast, everything else unicast. Parameters (environment, expanded by Cyclone when it
     reads this file; a missing required one stops the program at start with the message below):
       ACS_DDS_INTERFACE  this node's interface on the vehicle network (required), e.g. eth0
       ACS_DDS_SPDP_GROUP the discovery multicast group (optional, default 239.255.0.1,
                          Cyclone's); every node of one bus uses the same group
       ACS_DDS_LEASE      participant lease (optional, default 10 s, Cyclone's default)
       ACS_DDS_SPDP_INTERVAL  spontaneous participant announcements (optional, default 1 s
                          here instead of Cyclone's 8 s for a 10 s lease: after a partition
                          longer than the lease, or a restarted peer, discovery is back within
                          about a second)
       ACS_DDS_HEARTBEAT_INTERVAL  reliable writers' heartbeats (optional, default 20 ms here
                          instead of Cyclone's 100 ms: at 10 Hz with KEEP_LAST 1 a lost sample
                          is then repaired before the next one replaces it; with 100 ms it is
                          not, docs/network.md has the measurements)
     The interface must carry multicast (ip link: MULTICAST); multicast="true" uses it for
     multicast even where Cyclone would not by default. Domain and discovery tag as in
     cyclonedds-board-unicast.xml; docs/network.md. -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${ACS_DDS_INTERFACE:?ACS_DDS_INTERFACE (the interface of the vehicle network) is not set}" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <SPDPMulticastAddress>${ACS_DDS_SPDP_GROUP:-239.255.0.1}</SPDPMulticastAddress>
      <LeaseDuration>${ACS_DDS_LEASE:-10 s}</LeaseDuration>
      <SPDPInterval>${ACS_DDS_SPDP_INTERVAL:-1 s}</SPDPInterval>
    </Discovery>
    <Internal>
      <HeartbeatInterval>${ACS_DDS_HEARTBEAT_INTERVAL:-20 ms}</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
