// PeerDirectory: the participants a participant has discovered, by GUID prefix, with the name,
// host (Participant::kHostProperty) and role (Participant::kRoleProperty) each announced. It is
// the participant's listener: Fast DDS tells it of participants found, changed and lost. What it
// holds is what a peer claims; who a peer is under DDS Security is its certificate's
// (core/dds/identity_roster.h). Thread-safe.
#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "core/dds/run_identity.h"

namespace clrvis::dds {

class PeerDirectory : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

  // what the participant with this prefix announced; "" if it did not or is not known
  std::string HostOf(const GuidPrefix& prefix) const;
  std::string NameOf(const GuidPrefix& prefix) const;
  std::string RoleOf(const GuidPrefix& prefix) const;
  // the participants known now, by prefix
  std::vector<GuidPrefix> Known() const;

 private:
  mutable std::mutex mutex_;
  std::map<GuidPrefix, std::string> names_;
  std::map<GuidPrefix, std::string> hosts_;
  std::map<GuidPrefix, std::string> roles_;
};

}  // namespace clrvis::dds
