// Participant: one Fast DDS DomainParticipant with a publisher and a subscriber, created from
// a participant profile of the project's XML file (deploy/profiles/clrvis.xml): shared memory
// with a segment large enough for image and weight samples, UDPv4 for other hosts.
//
// Owns every entity made through it (topics, writers, readers) and deletes them in reverse
// order of creation when destroyed, so a normal exit leaves nothing in /dev/shm. Creation and
// destruction are not thread-safe; the entities themselves may be used from any thread.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/dds/identity_roster.h"
#include "core/dds/participant_options.h"
#include "core/dds/run_identity.h"
#include "core/status.h"

namespace eprosima::fastrtps::rtps {
struct InstanceHandle_t;
struct GUID_t;
}  // namespace eprosima::fastrtps::rtps

namespace eprosima::fastdds::dds {
class DomainParticipant;
struct SampleInfo;
class Publisher;
class Subscriber;
class Topic;
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace clrvis::dds {

class PeerDirectory;  // core/dds/peer_directory.h

// The participant part (GUID prefix) of a Fast DDS GUID.
GuidPrefix PrefixOfGuid(const eprosima::fastrtps::rtps::GUID_t& guid);

class Participant {
 public:
  static StatusOr<std::unique_ptr<Participant>> Create(const ParticipantOptions& options);
  ~Participant();

  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers `type` (taking ownership) if its name is new, then finds or creates the topic.
  StatusOr<eprosima::fastdds::dds::Topic*> GetTopic(const std::string& topic_name,
                                                    eprosima::fastdds::dds::TopicDataType* type);

  eprosima::fastdds::dds::DomainParticipant* raw() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  const ParticipantOptions& options() const { return options_; }

  // Whether a sample of `topic` from the writer with this handle is the run's to take: its
  // writer's role (with a keystore: its authenticated certificate's, core/dds/identity_roster.h;
  // else by the run id; without either, every sample is taken) may publish `topic`, and is
  // `claimed_role`, the role a NodeStatus says it is of (nullptr for other topics); under DDS
  // Security a replayer's samples reach a recorder only, never a run's nodes, launcher or status
  // tool. A sample refused is
  // counted. Thread-safe.
  bool Accepts(const eprosima::fastrtps::rtps::InstanceHandle_t& writer, const char* topic,
               const std::string* claimed_role);
  // samples refused by Accepts: not from a writer of the run that may publish their topic
  uint64_t foreign_samples() const { return foreign_.load(); }

  // The role of the discovered participant with GUID prefix `prefix`: with a keystore, its
  // certificate's; else by the run id in it when this participant has one, else by the role it
  // announced (kRoleProperty) or, failing that, its name ("actor-3": actor); "" if unknown or
  // not of the run. Thread-safe.
  std::string RoleOfPeer(const GuidPrefix& prefix) const;
  // Who wrote a sample: its participant's GUID prefix as hex (a key per participant), the host
  // name that participant announced (kHostProperty; "" if unknown), and with a keystore the
  // name of its certificate ("" if none of the keystore's). Thread-safe.
  struct SampleWriter {
    std::string key, host, identity;
  };
  SampleWriter WriterOf(const eprosima::fastdds::dds::SampleInfo& info) const;
  static constexpr const char* kHostProperty = "clrvis.host";
  // the role (ParticipantOptions::identity) a participant announces, for peers without a run
  // id (a secure run's: there, too, it is what the participant claims, as its name is)
  static constexpr const char* kRoleProperty = "clrvis.role";

  // The roles of the participants this one has an endpoint matched with, in the roles table's
  // order, each once. With DDS Security endpoints match only after the two participants'
  // handshake (discovery alone matches none), so a role here is one this participant can talk
  // to. Thread-safe.
  std::vector<std::string> MatchedRoles() const;
  // The same, of the endpoints of `topic` alone. Thread-safe.
  std::vector<std::string> MatchedRolesOn(const std::string& topic) const;
  // The participants of `role` this one has discovered (with DDS Security: whose handshake
  // finished), matched or not, by GUID prefix. Thread-safe.
  std::vector<GuidPrefix> DiscoveredOfRole(const std::string& role) const;
  // this participant's GUID prefix (with DDS Security: the one derived from its certificate)
  GuidPrefix prefix() const;
  // By the endpoints' listeners (core/dds/endpoint.h): an endpoint of participant `remote`
  // matched this participant's endpoint of `topic` (+1) or stopped matching (-1). Thread-safe.
  void CountMatch(const std::string& topic, const GuidPrefix& remote, int delta);

 private:
  explicit Participant(ParticipantOptions options);
  // the roles of `peers` (RoleOfPeer), in the roles table's order, each once
  std::vector<std::string> RolesOf(const std::vector<GuidPrefix>& peers) const;
  // the roles matched on the endpoints of `*topic`, or of every topic (nullptr)
  std::vector<std::string> RolesMatchedOn(const std::string* topic) const;

  ParticipantOptions options_;
  std::optional<RunId> run_id_;  // when options_.run_id is given and there is no keystore
  std::unique_ptr<IdentityRoster> roster_;  // with a keystore
  std::atomic<uint64_t> foreign_{0};
  std::mutex mutex_;
  mutable std::mutex matches_mutex_;
  // matched endpoint pairs, by topic and the remote participant
  std::map<std::string, std::map<GuidPrefix, int>> matches_;
  std::unique_ptr<PeerDirectory> discovery_;  // the participants discovered
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

}  // namespace clrvis::dds
