// How a participant finds its peers, from its options (core/dds/participant.h): the RTPS
// well-known ports of a domain, discovery by multicast, by unicast peers (every participant
// port of each peer host) or through a discovery server, and a loopback-only participant's
// transports bound to 127.0.0.1 with unicast to every participant port of this host. Used by
// Participant::Create only.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "core/dds/participant.h"
#include "core/status.h"

namespace clrvis::dds {

// Discovery by the options' peers or discovery server (nothing to add for multicast alone).
Status ApplyDiscovery(const ParticipantOptions& o,
                      eprosima::fastdds::dds::DomainParticipantQos* qos);

// The profile's UDP transports, each a copy bound to 127.0.0.1 (the profile's own descriptors
// are shared by every participant made from it), and discovery by unicast to every participant
// port of the domain on this host (multicast does not go over the loopback interface).
Status ApplyLoopbackOnly(const ParticipantOptions& o,
                         eprosima::fastdds::dds::DomainParticipantQos* qos);

// A participant of a profile with shared memory whose id Fast DDS would choose: the id
// UnusedParticipantId gives, if any (core/dds/rtps_ports.h: a restarted node must not take a dead
// one's ports). Whether it set one.
bool ChooseParticipantId(int domain, eprosima::fastdds::dds::DomainParticipantQos* qos);

}  // namespace clrvis::dds
