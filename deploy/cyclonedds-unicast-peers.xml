<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS (rmw_cyclonedds, the Python peers) on a network without multicast: discovery by a unicast peer
  list. Use it with CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds-unicast-peers.xml on the ROS 2 / Python side.

  Addresses: the ROS 2 peers' host is 192.168.229.2 and cdik's host is 192.168.229.1, as in
  fastdds-unicast-peers.xml (cdik's side of the same set-up; the interop test's network namespaces use exactly
  these addresses). Edit both files for your network.
  - AllowMulticast false: no multicast at all, discovery or data;
  - Peers: cdik's host; Cyclone sends its participant announcements there, to the discovery ports of the first
    MaxAutoParticipantIndex + 1 participants of the domain, and cdik answers to the locators they carry;
  - ParticipantIndex auto: each Cyclone process on this host takes its own unicast discovery port, so several
    ROS 2 processes on one host can be found (cdik's initial peers list reaches the first four of them directly).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="192.168.229.2"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.168.229.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
