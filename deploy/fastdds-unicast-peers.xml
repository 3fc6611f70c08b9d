<?xml version="1.0" encoding="UTF-8"?>
<!--
  cdik on a network without multicast: UDPv4 only, discovery by unicast peer lists (Fast DDS "initial peers").
  Load it beside cdik's own QoS file with FASTRTPS_DEFAULT_PROFILES_FILE=deploy/fastdds-unicast-peers.xml
  and select the profile with `dds.participant_profile: cdik_participant_unicast_peers` (the node) or
  the option participant-profile of cdik-operator and cdik-listener.

  Addresses: this host is 192.168.229.1, the ROS 2 / Cyclone DDS peers' host is 192.168.229.2 (the interop
  test's network namespaces use exactly these; edit both for your network). The peers' side lists this host in
  its Cyclone `Peers` (cyclonedds-unicast-peers.xml).
  - metatrafficUnicastLocatorList set and no metatrafficMulticastLocatorList: Fast DDS then neither listens nor
    announces on the multicast discovery group;
  - initialPeersList: where this participant sends its announcements (ports derived from the domain id and
    participant ids 0..maxInitialPeersRange-1, so several peer processes on that host are reached).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>cdik_unicast_udpv4</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="cdik_participant_unicast_peers">
      <rtps>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>192.168.229.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>192.168.229.2</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>192.168.229.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <propertiesPolicy>
          <properties>
            <property>
              <name>cdik.transports</name>
              <value>cdik_unicast_udpv4</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
