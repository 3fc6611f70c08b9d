<?xml version="1.0" encoding="UTF-8"?>
<!--
  cdik with a Fast DDS Discovery Server (the ROS 2 ROS_DISCOVERY_SERVER set-up): participants find each other
  only through the server, no multicast. Cyclone DDS cannot join a Fast DDS discovery server; this is for cdik
  and Fast DDS peers (rmw_fastrtps nodes with ROS_DISCOVERY_SERVER=192.168.229.1:11811 use the same server).

  The server (on cdik's host, 192.168.229.1, UDP port 11811; GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 is
  the one `fastdds discovery -i 0` and ROS_DISCOVERY_SERVER's first entry use):
    fastdds discovery -x cdik_discovery_server@deploy/fastdds-discovery-server.xml
  The clients, cdik_node (`dds.participant_profile: cdik_participant_discovery_client`) and cdik-operator /
  cdik-listener (the option participant-profile with the same name), load this file beside cdik's QoS file:
    FASTRTPS_DEFAULT_PROFILES_FILE=deploy/fastdds-discovery-server.xml
  Clients use UDPv4 only (the server speaks UDP; shared memory would also hide whether traffic crosses hosts).
  No profile here is a default profile, so loading the file changes no other participant.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>cdik_discovery_client_udpv4</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="cdik_discovery_server">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>192.168.229.1</address>
                <port>11811</port>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="cdik_participant_discovery_client">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>192.168.229.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <propertiesPolicy>
          <properties>
            <property>
              <name>cdik.transports</name>
              <value>cdik_discovery_client_udpv4</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
