#include "core/dds/discovery_qos.h"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <memory>
#include <string>

#include "core/config.h"
#include "core/dds/rtps_ports.h"

namespace clrvis::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

eprosima::fastrtps::rtps::Locator_t UdpLocator(const std::string& address, int port) {
  eprosima::fastrtps::rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
  locator.port = static_cast<uint32_t>(port);
  return locator;
}

}  // namespace

Status ApplyLoopbackOnly(const ParticipantOptions& o, fdds::DomainParticipantQos* qos) {
  auto& transports = qos->transport().user_transports;
  for (auto& t : transports) {
    const auto udp =
        std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t);
    if (!udp) continue;
    auto local = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
    local->interfaceWhiteList = {"127.0.0.1"};
    t = local;
  }
  if (qos->transport().use_builtin_transports) {
    return InvalidArgument("a loopback-only participant needs a profile with its own transports");
  }
  // every participant id a domain's ports leave room for (a host may hold many participants of
  // one domain: two runs, each with its nodes and actors; two that both came after the
  // sixteenth would never announce to each other with fewer)
  auto& builtin = qos->wire_protocol().builtin;
  for (int participant = 0; participant < kParticipantsPerDomain; ++participant) {
    builtin.initialPeersList.push_back(
        UdpLocator("127.0.0.1", MetatrafficUnicastPort(o.domain_id, participant)));
  }
  return Status::Ok();
}

Status ApplyDiscovery(const ParticipantOptions& o, fdds::DomainParticipantQos* qos) {
  auto& builtin = qos->wire_protocol().builtin;
  if (!o.peers.empty()) {
    // unicast to the peers, and multicast still, so this host's own nodes keep finding us
    builtin.initialPeersList.push_back(
        UdpLocator("239.255.0.1", DiscoveryMulticastPort(o.domain_id)));
    for (const std::string& peer : o.peers) {
      std::string address;
      int port = 0;
      CLRVIS_RETURN_IF_ERROR(ParseHostPort(peer, &address, &port));
      if (port != 0) {
        builtin.initialPeersList.push_back(UdpLocator(address, port));
        continue;
      }
      for (int participant = 0; participant < 16; ++participant) {
        builtin.initialPeersList.push_back(
            UdpLocator(address, MetatrafficUnicastPort(o.domain_id, participant)));
      }
    }
  }
  if (!o.discovery_server.empty()) {
    std::string address;
    int port = 0;
    CLRVIS_RETURN_IF_ERROR(ParseHostPort(o.discovery_server, &address, &port));
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    server.metatrafficUnicastLocatorList.push_back(
        UdpLocator(address, port == 0 ? eprosima::fastdds::rtps::DEFAULT_ROS2_SERVER_PORT : port));
    builtin.discovery_config.discoveryProtocol =
        eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    builtin.discovery_config.m_DiscoveryServers.push_back(server);
  }
  return Status::Ok();
}

bool ChooseParticipantId(int domain, fdds::DomainParticipantQos* qos) {
  const auto& transports = qos->transport().user_transports;
  const bool shared_memory = std::any_of(transports.begin(), transports.end(), [](const auto& t) {
    return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t) !=
           nullptr;
  });
  if (!shared_memory || qos->wire_protocol().participant_id >= 0) return false;
  qos->wire_protocol().participant_id = UnusedParticipantId(domain);
  return qos->wire_protocol().participant_id >= 0;
}

}  // namespace clrvis::dds
