<?xml version="1.0" encoding="UTF-8"?>
<!-- A Fast DDS participant profile for a Discovery Server client, for processes that do not take
     the discovery-server flag (third-party tools, or roles started with dds.xml_profile set to this file).
     lcerl's roles do the same in code (common/dds/participant.cc) when given an address. Replace SERVER_IP and
     SERVER_PORT with the discovery server's (deploy/multihost/discovery_server.sh prints them). The prefix is
     the one of server id 0 (`fastdds discovery -i 0`). Large UDP buffers: dds-notes, 300 KB actors over UDP. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>lcerl_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="lcerl_discovery_client" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>lcerl_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>SERVER_IP</address>
                      <port>SERVER_PORT</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
