<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profiles of CLRVis.

  clrvis_participant (default): shared memory between processes of one machine, with a 64 MiB
  segment so a 100x100 image or a multi-megabyte weight vector fits without crowding the
  segment, and UDPv4 for actors on other hosts. Peers on other hosts are found by multicast
  discovery on the domain, or by initial peers / a discovery server (see README, "Actors
  across hosts").

  clrvis_udp_only: UDPv4 alone, for tests and set-ups where shared memory must not be used
  (processes in different network namespaces or containers).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>clrvis_shm</transport_id>
        <type>SHM</type>
        <segment_size>67108864</segment_size>
        <maxMessageSize>4194304</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>clrvis_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="clrvis_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>clrvis_shm</transport_id>
          <transport_id>clrvis_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="clrvis_udp_only">
      <rtps>
        <userTransports>
          <transport_id>clrvis_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
