#include "core/dds/participant.h"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fstream>
#include <map>
#include <set>

#include "core/config.h"
#include "core/dds/builtin_profile.h"
#include "core/dds/discovery_qos.h"
#include "core/dds/peer_directory.h"
#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "core/files.h"
#include "core/host_name.h"

namespace clrvis::dds {

namespace fdds = eprosima::fastdds::dds;

GuidPrefix PrefixOfGuid(const eprosima::fastrtps::rtps::GUID_t& guid) {
  GuidPrefix prefix;
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), prefix.begin());
  return prefix;
}

Participant::Participant(ParticipantOptions options) : options_(std::move(options)) {}

Participant::SampleWriter Participant::WriterOf(
    const eprosima::fastdds::dds::SampleInfo& info) const {
  const GuidPrefix prefix = PrefixOfGuid(info.sample_identity.writer_guid());
  KnownIdentity who;
  if (roster_ == nullptr || !roster_->Find(prefix, &who)) who.name.clear();
  return {Hex(prefix.data(), prefix.size()), discovery_->HostOf(prefix), who.name};
}

std::string Participant::RoleOfPeer(const GuidPrefix& prefix) const {
  if (roster_ != nullptr) {
    KnownIdentity who;
    return roster_->Find(prefix, &who) && FindRole(who.role) != nullptr ? who.role : "";
  }
  if (run_id_) return RoleOf(*run_id_, prefix).value_or("");
  // the role it announced, else the one its name starts with ("actor-3": actor)
  std::string role = discovery_->RoleOf(prefix);
  if (role.empty()) {
    const std::string name = discovery_->NameOf(prefix);
    role = name.substr(0, name.find('-'));
  }
  return FindRole(role) != nullptr ? role : "";
}

StatusOr<std::unique_ptr<Participant>> Participant::Create(const ParticipantOptions& options) {
  ParticipantOptions resolved = options;
  if (resolved.partition == kNoRunPartition) {
    return InvalidArgument(std::string("the partition '") + kNoRunPartition +
                           "' is the one of no run (the standing permissions of identities with "
                           "per-run grants only name it): choose another");
  }
  if (resolved.profile_file.empty()) resolved.profile_file = DefaultProfileFile();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // a file loaded twice is harmless (Fast DDS knows it by name); the built-in profile is
  // loaded once per process (a second load of the same string logs an error for each profile)
  std::string profiles = "the built-in DDS profile (deploy/profiles/clrvis.xml)";
  if (resolved.profile_file.empty()) {
    static const bool loaded = [factory] {
      const std::string xml = BuiltinDdsProfile("clrvis.xml");
      return factory->load_XML_profiles_string(xml.data(), xml.size()) == ReturnCode_t::RETCODE_OK;
    }();
    if (!loaded) return Internal(profiles + " does not load");
  } else {
    profiles = "DDS profile file '" + resolved.profile_file + "'";
    if (!std::ifstream(resolved.profile_file)) return NotFound(profiles + " cannot be opened");
    if (factory->load_XML_profiles_file(resolved.profile_file) != ReturnCode_t::RETCODE_OK) {
      return InvalidArgument(profiles + " is not a valid Fast DDS XML profile file");
    }
  }
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(resolved.profile_name, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return NotFound(profiles + " has no participant profile '" + resolved.profile_name + "'");
  }
  qos.name(resolved.name);
  // the host it runs on, announced with it (for `clrvis status`)
  qos.properties().properties().emplace_back(kHostProperty, HostName(), /*propagate=*/true);
  if (resolved.identity.empty()) resolved.identity = resolved.role;
  if (!resolved.keystore.empty()) {
    CLRVIS_RETURN_IF_ERROR(CheckKeystore(resolved.keystore, resolved.identity));
    CLRVIS_ASSIGN_OR_RETURN(const std::string role,
                            RoleOfIdentity(resolved.keystore, resolved.identity));
    if (resolved.role.empty()) resolved.role = role;
    if (role != resolved.role) {
      return InvalidArgument("identity '" + resolved.identity + "' of keystore '" +
                             resolved.keystore + "' is a " + role + "'s, not a " + resolved.role +
                             "'s: give the node an identity of its role (--identity NAME)");
    }
    if (!resolved.permissions.empty()) {
      resolved.permissions = Absolute(resolved.permissions);
      if (::access(resolved.permissions.c_str(), R_OK) != 0) {
        return NotFound("cannot read the signed permissions '" + resolved.permissions +
                        "' (--permissions; a run's are made by clrvis run --permissions-ca)");
      }
    } else {
      const std::string standing =
          KeystoreFilesOf(resolved.keystore, resolved.identity).permissions;
      CLRVIS_ASSIGN_OR_RETURN(const bool per_run_only, GrantsPerRunOnly(standing));
      if (per_run_only) {
        return FailedPrecondition(
            "identity '" + resolved.identity + "' of keystore '" + resolved.keystore +
            "' has per-run grants only (its standing permissions join no run): give the node "
            "this run's (--permissions FILE, from `clrvis security grant " +
            resolved.keystore + " " + resolved.identity +
            " --partition P --out FILE`), or start the run with "
            "`clrvis run --permissions-ca CADIR`");
      }
    }
  } else if (!resolved.permissions.empty()) {
    return InvalidArgument("permissions '" + resolved.permissions +
                           "' are given without a keystore (--keystore DIR)");
  }
  if (resolved.role.empty()) resolved.role = resolved.identity;
  if (!resolved.role.empty()) {
    qos.properties().properties().emplace_back(kRoleProperty, resolved.role, /*propagate=*/true);
  }
  CLRVIS_RETURN_IF_ERROR(ApplyDiscovery(resolved, &qos));
  if (resolved.loopback_only) {
    if (!resolved.peers.empty() || !resolved.discovery_server.empty()) {
      return InvalidArgument("a loopback-only participant cannot have peers or a discovery server");
    }
    CLRVIS_RETURN_IF_ERROR(ApplyLoopbackOnly(resolved, &qos));
  }

  if (!resolved.keystore.empty()) {
    if (!resolved.discovery_server.empty()) {
      return InvalidArgument(
          "a discovery server is not used with DDS Security here: give the hosts as peers");
    }
    for (const auto& [name, value] :
         SecurityProperties(resolved.keystore, resolved.identity, resolved.permissions)) {
      qos.properties().properties().emplace_back(name, value);
    }
  }

  std::unique_ptr<Participant> self(new Participant(resolved));
  // the run's writers known by their GUID prefix; under DDS Security the authentication plugin
  // derives the prefix from the certificate, and the permissions decide instead
  if (!resolved.run_id.empty() && resolved.keystore.empty()) {
    CLRVIS_ASSIGN_OR_RETURN(const RunId id, ParseRunId(resolved.run_id));
    CLRVIS_ASSIGN_OR_RETURN(const GuidPrefix prefix, PrefixOf(id, resolved.role));
    std::copy(prefix.begin(), prefix.end(), qos.wire_protocol().prefix.value);
    self->run_id_ = id;
  }
  if (!resolved.keystore.empty()) {
    self->roster_ = std::make_unique<IdentityRoster>(resolved.keystore);
  }
  self->discovery_ = std::make_unique<PeerDirectory>();
  // the listener is told of participants found and lost (no status of the mask is wanted)
  // if Fast DDS refuses the id chosen (another participant of this process has it), its own
  const bool chosen = ChooseParticipantId(resolved.domain_id, &qos);
  self->participant_ = factory->create_participant(resolved.domain_id, qos, self->discovery_.get(),
                                                   fdds::StatusMask::none());
  if (self->participant_ == nullptr && chosen) {
    qos.wire_protocol().participant_id = -1;
    self->participant_ = factory->create_participant(
        resolved.domain_id, qos, self->discovery_.get(), fdds::StatusMask::none());
  }
  if (self->participant_ == nullptr) {
    return Internal(
        "Fast DDS refused to create participant '" + resolved.name + "' on domain " +
        std::to_string(resolved.domain_id) + " with profile '" + resolved.profile_name + "'" +
        (resolved.keystore.empty()
             ? std::string()
             : " and identity '" + resolved.identity + "' of keystore '" + resolved.keystore +
                   "' (its certificate, permissions or governance were refused: "
                   "see Fast DDS's message above)"));
  }
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!resolved.partition.empty()) {
    publisher_qos.partition().push_back(resolved.partition.c_str());
    subscriber_qos.partition().push_back(resolved.partition.c_str());
  }
  self->publisher_ = self->participant_->create_publisher(publisher_qos);
  self->subscriber_ = self->participant_->create_subscriber(subscriber_qos);
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr) {
    return Internal("Fast DDS refused to create a publisher or subscriber");
  }
  return self;
}

StatusOr<fdds::Topic*> Participant::GetTopic(const std::string& topic_name,
                                             fdds::TopicDataType* type) {
  std::lock_guard<std::mutex> lock(mutex_);
  fdds::TypeSupport support(type);  // owns `type` from here on
  const std::string type_name = support.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      return Internal("cannot register DDS type '" + type_name + "'");
    }
  }
  if (auto* found = participant_->lookup_topicdescription(topic_name); found != nullptr) {
    auto* topic = dynamic_cast<fdds::Topic*>(found);
    if (topic == nullptr || topic->get_type_name() != type_name) {
      return InvalidArgument("topic '" + topic_name + "' already exists with another type");
    }
    return topic;
  }
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) return Internal("cannot create DDS topic '" + topic_name + "'");
  return topic;
}

bool Participant::Accepts(const eprosima::fastrtps::rtps::InstanceHandle_t& writer,
                          const char* topic, const std::string* claimed_role) {
  if (!run_id_ && roster_ == nullptr) return true;
  const GuidPrefix prefix = PrefixOfGuid(eprosima::fastrtps::rtps::iHandle2GUID(writer));
  std::optional<std::string> role;
  if (roster_ != nullptr) {
    if (std::string r = RoleOfPeer(prefix); !r.empty()) role = r;
  } else {
    role = RoleOf(*run_id_, prefix);
  }
  // a replayer of the run speaks for the roles it recorded; under DDS Security only to a
  // recorder (its identity may publish every topic, if only in capture partitions: a capture of
  // another run must move no node's version or round marks, and no launcher's or status tool's
  // view of who is running)
  const bool replayed_to_other =
      roster_ != nullptr && role && *role == "replayer" && options_.role != "recorder";
  const bool ok = role && MayPublish(*role, topic) && !replayed_to_other &&
                  (claimed_role == nullptr || *claimed_role == *role || *role == "replayer");
  if (!ok) foreign_.fetch_add(1);
  return ok;
}

void Participant::CountMatch(const std::string& topic, const GuidPrefix& remote, int delta) {
  std::lock_guard<std::mutex> lock(matches_mutex_);
  std::map<GuidPrefix, int>& of_topic = matches_[topic];
  int& n = of_topic[remote];
  n += delta;
  if (n <= 0) of_topic.erase(remote);
}

std::vector<std::string> Participant::RolesOf(const std::vector<GuidPrefix>& peers) const {
  std::set<std::string> seen;
  for (const GuidPrefix& p : peers) {
    const std::string role = RoleOfPeer(p);
    if (!role.empty()) seen.insert(role);
  }
  std::vector<std::string> roles;
  for (const RoleTopics& r : Roles()) {
    if (seen.count(r.role) != 0) roles.push_back(r.role);
  }
  return roles;
}

std::vector<std::string> Participant::MatchedRoles() const { return RolesMatchedOn(nullptr); }

std::vector<GuidPrefix> Participant::DiscoveredOfRole(const std::string& role) const {
  std::vector<GuidPrefix> of_role;
  for (const GuidPrefix& p : discovery_->Known()) {
    if (RoleOfPeer(p) == role) of_role.push_back(p);
  }
  return of_role;
}

GuidPrefix Participant::prefix() const { return PrefixOfGuid(participant_->guid()); }

std::vector<std::string> Participant::MatchedRolesOn(const std::string& topic) const {
  return RolesMatchedOn(&topic);
}

std::vector<std::string> Participant::RolesMatchedOn(const std::string* topic) const {
  std::vector<GuidPrefix> peers;
  {
    std::lock_guard<std::mutex> lock(matches_mutex_);
    for (const auto& [t, of_topic] : matches_) {
      if (topic != nullptr && t != *topic) continue;
      for (const auto& [prefix, n] : of_topic) peers.push_back(prefix);
    }
  }
  return RolesOf(peers);
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  // the listener first (no discovery callback reaches a half-deleted participant), then
  // readers and writers, publisher/subscriber and topics, then the participant; a refusal is
  // said (a participant left behind keeps its shared memory until Fast DDS sweeps it)
  (void)participant_->set_listener(nullptr);
  if (participant_->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "dds: participant '%s': its entities could not all be deleted\n",
                 options_.name.c_str());
  }
  if (fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_) !=
      ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "dds: participant '%s' could not be deleted\n", options_.name.c_str());
  }
}

}  // namespace clrvis::dds
