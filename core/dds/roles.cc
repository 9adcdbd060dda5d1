#include "core/dds/roles.h"

#include <algorithm>

#include "core/dds/topics.h"

namespace clrvis::dds {

namespace {

template <typename T>
std::string Name() {
  return TopicTraits<T>::kName;
}

std::vector<std::string> AllTopics() {
  std::vector<std::string> topics;
  ForEachMessageType(
      [&topics](auto tag) { topics.push_back(Name<typename decltype(tag)::type>()); });
  return topics;
}

std::vector<RoleTopics> MakeRoles() {
  using namespace msg;
  const std::string status = Name<NodeStatus>();
  return {
      {"learner",
       {Name<PolicyWeights>(), Name<RewardModelWeights>(), Name<SampleRequest>(), status},
       {Name<RolloutChunk>(), Name<LabelFrame>(), Name<ClusterRanking>(), Name<Comparisons>(),
        status},
       {"actor"}},
      {"embedder",
       {Name<StateMap>(), status},
       {Name<SampleRequest>(), Name<LabelFrame>(), Name<RewardModelWeights>()},
       {}},
      {"labeler",
       {Name<ClusterRanking>(), Name<Comparisons>(), status},
       {Name<SampleRequest>(), Name<LabelFrame>(), Name<StateMap>(), Name<RewardModelWeights>()},
       {}},
      {"actor",
       {Name<RolloutChunk>(), Name<LabelFrame>(), status},
       {Name<PolicyWeights>(), Name<SampleRequest>(), status},
       {}},
      {"launcher", {}, {status}, {}},
      {"recorder", {}, AllTopics(), {}},
      {"replayer", AllTopics(), {}, {}},
  };
}

bool Has(const std::vector<std::string>& topics, const std::string& topic) {
  return std::find(topics.begin(), topics.end(), topic) != topics.end();
}

}  // namespace

bool IsNodeRole(const std::string& role) {
  return role == "learner" || role == "embedder" || role == "labeler" || role == "actor";
}

bool IsCapturePartition(const std::string& partition) {
  return partition.rfind(kCapturePartitionPrefix, 0) == 0;
}

std::vector<std::string> StandingPartitionsOf(const std::string& role, bool per_run_only) {
  if (role == "replayer") return {std::string(kCapturePartitionPrefix) + "*"};
  if (per_run_only) return {kNoRunPartition};
  return {"*"};
}

const std::vector<RoleTopics>& Roles() {
  static const std::vector<RoleTopics> roles = MakeRoles();
  return roles;
}

const RoleTopics* FindRole(const std::string& role) {
  for (const RoleTopics& r : Roles()) {
    if (r.role == role) return &r;
  }
  return nullptr;
}

bool MayPublish(const std::string& role, const std::string& topic) {
  const RoleTopics* r = FindRole(role);
  return r != nullptr && std::find(r->publish.begin(), r->publish.end(), topic) != r->publish.end();
}

std::vector<std::string> NodeReadersOf(const std::string& topic) {
  std::vector<std::string> readers;
  for (const RoleTopics& r : Roles()) {
    if (IsNodeRole(r.role) && Has(r.subscribe, topic)) readers.push_back(r.role);
  }
  return readers;
}

std::vector<std::string> PeersOf(const std::string& role) {
  const RoleTopics* self = FindRole(role);
  std::vector<std::string> peers;
  if (self == nullptr || !IsNodeRole(role)) return peers;
  const std::string status = TopicTraits<msg::NodeStatus>::kName;
  for (const RoleTopics& r : Roles()) {
    if (r.role == role || !IsNodeRole(r.role)) continue;
    bool shares = false;
    for (const std::string& t : self->subscribe) shares |= t != status && Has(r.publish, t);
    for (const std::string& t : self->publish) shares |= t != status && Has(r.subscribe, t);
    if (shares) peers.push_back(r.role);
  }
  return peers;
}

std::vector<std::string> SharedTopics(const std::string& role, const std::string& peer) {
  const RoleTopics* self = FindRole(role);
  const RoleTopics* other = FindRole(peer);
  std::vector<std::string> shared;
  if (self == nullptr || other == nullptr) return shared;
  const std::string status = TopicTraits<msg::NodeStatus>::kName;
  const bool status_shared =
      Has(self->works_from_status_of, peer) || Has(other->works_from_status_of, role);
  for (const std::string& t : AllTopics()) {
    if (t == status && !status_shared) continue;
    if ((Has(self->subscribe, t) && Has(other->publish, t)) ||
        (Has(self->publish, t) && Has(other->subscribe, t))) {
      shared.push_back(t);
    }
  }
  return shared;
}

std::string RoleNames() {
  std::string names;
  for (const RoleTopics& r : Roles()) names += (names.empty() ? "" : ", ") + r.role;
  return names;
}

}  // namespace clrvis::dds
