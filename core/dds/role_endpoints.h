// RoleEndpoints: a node's readers and writers as the roles table (core/dds/roles.h) gives its
// role. A writer is made only for a topic the role publishes and a reader only for one it
// subscribes (else an error naming the role, the topic and the table), and AllMade() says
// whether the node has made every endpoint the table gives it: the table, the DDS permissions
// signed from it (deploy/security/security_documents.h) and what a node opens cannot drift
// apart. A test's participant that must speak what its role may not (a forger) uses Writer<T>
// and Reader<T> directly.
#pragma once

#include <memory>
#include <set>
#include <string>

#include "core/dds/endpoint.h"
#include "core/dds/roles.h"

namespace clrvis::dds {

class RoleEndpoints {
 public:
  // `participant` (outlives this) as `role`, a role of the table
  static StatusOr<RoleEndpoints> Of(Participant* participant, const std::string& role);

  template <typename T>
  StatusOr<std::unique_ptr<Writer<T>>> MakeWriter() {
    CLRVIS_RETURN_IF_ERROR(Take(TopicTraits<T>::kName, /*publish=*/true));
    return Writer<T>::Create(participant_);
  }
  template <typename T>
  StatusOr<std::unique_ptr<Reader<T>>> MakeReader() {
    CLRVIS_RETURN_IF_ERROR(Take(TopicTraits<T>::kName, /*publish=*/false));
    return Reader<T>::Create(participant_);
  }

  // OK once every topic the table has the role publish or subscribe has its endpoint; else an
  // error naming those without one (the table grants what the node never uses).
  Status AllMade() const;

  const std::string& role() const { return role_->role; }
  Participant* participant() const { return participant_; }

 private:
  RoleEndpoints(Participant* participant, const RoleTopics* role)
      : participant_(participant), role_(role) {}
  Status Take(const std::string& topic, bool publish);

  Participant* participant_;
  const RoleTopics* role_;
  std::set<std::string> published_, subscribed_;
};

}  // namespace clrvis::dds
