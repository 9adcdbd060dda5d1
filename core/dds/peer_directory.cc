#include "core/dds/peer_directory.h"

#include "core/dds/participant.h"

namespace clrvis::dds {

namespace {

std::string Find(const std::map<GuidPrefix, std::string>& of, const GuidPrefix& prefix) {
  const auto it = of.find(prefix);
  return it == of.end() ? std::string() : it->second;
}

}  // namespace

void PeerDirectory::on_participant_discovery(
    eprosima::fastdds::dds::DomainParticipant*,
    eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  const GuidPrefix prefix = PrefixOfGuid(info.info.m_guid);
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == Info::DISCOVERED_PARTICIPANT || info.status == Info::CHANGED_QOS_PARTICIPANT) {
    names_[prefix] = info.info.m_participantName.to_string();
    for (const auto& property : info.info.m_properties) {
      if (property.first() == Participant::kHostProperty) hosts_[prefix] = property.second();
      if (property.first() == Participant::kRoleProperty) roles_[prefix] = property.second();
    }
  } else {
    names_.erase(prefix);
    hosts_.erase(prefix);
    roles_.erase(prefix);
  }
}

std::string PeerDirectory::HostOf(const GuidPrefix& prefix) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Find(hosts_, prefix);
}

std::string PeerDirectory::NameOf(const GuidPrefix& prefix) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Find(names_, prefix);
}

std::string PeerDirectory::RoleOf(const GuidPrefix& prefix) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Find(roles_, prefix);
}

std::vector<GuidPrefix> PeerDirectory::Known() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<GuidPrefix> known;
  for (const auto& [prefix, name] : names_) known.push_back(prefix);
  return known;
}

}  // namespace clrvis::dds
