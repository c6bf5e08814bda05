<?xml version="1.0" encoding="UTF-8" ?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- Cyclone DDS 0.10.2 for a board on a network without multicast: unicast discovery to
     listed peers, data unicast. Parameters (environment, expanded by Cyclone when it reads
     this file; a missing required one stops the program at start with the message below):
       ACS_DDS_INTERFACE  this node's interface on the vehicle network (required), e.g. eth0
       ACS_DDS_SELF       this node's own address on it (required): a second process on the
                          same node (a monitor, a restarted task) is found through it
       ACS_DDS_PEER       the address of the node that talks to this one (required): the board
                          lists the sensor/actuator or HIL node, that node lists the board
       ACS_DDS_PEER2      a third node (optional; default: ACS_DDS_PEER again)
       ACS_DDS_LEASE      participant lease (optional, default 10 s, Cyclone's default): a peer
                          silent this long is dropped and found again by its next SPDP message
       ACS_DDS_SPDP_INTERVAL  spontaneous participant announcements (optional, default 1 s
                          here instead of Cyclone's 8 s for a 10 s lease: after a partition
                          longer than the lease, or a restarted peer, discovery is back within
                          about a second)
       ACS_DDS_HEARTBEAT_INTERVAL  reliable writers' heartbeats (optional, default 20 ms here
                          instead of Cyclone's 100 ms: at 10 Hz with KEEP_LAST 1 a lost sample
                          is then repaired before the next one replaces it; with 100 ms it is
                          not, docs/network.md has the measurements)
     Domain: the domain id the programs are given (their domain option). Discovery tag: add
     ",<Discovery><Tag>…</Tag></Discovery>" to CYCLONEDDS_URI (the tests do). docs/network.md
     shows a deployment and the test bed that exercises this file (tests/network/). -->
<CycloneDDS>
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${ACS_DDS_INTERFACE:?ACS_DDS_INTERFACE (the interface of the vehicle network) is not set}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <LeaseDuration>${ACS_DDS_LEASE:-10 s}</LeaseDuration>
      <SPDPInterval>${ACS_DDS_SPDP_INTERVAL:-1 s}</SPDPInterval>
      <Peers>
        <Peer address="${ACS_DDS_SELF:?ACS_DDS_SELF (this node's address on ACS_DDS_INTERFACE) is not set}"/>
        <Peer address="${ACS_DDS_PEER:?ACS_DDS_PEER (the address of the other node) is not set}"/>
        <Peer address="${ACS_DDS_PEER2:-${ACS_DDS_PEER}}"/>
      </Peers>
    </Discovery>
    <Internal>
      <HeartbeatInterval>${ACS_DDS_HEARTBEAT_INTERVAL:-20 ms}</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
