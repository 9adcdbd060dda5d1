#include "core/dds/role_endpoints.h"

#include <algorithm>

namespace clrvis::dds {

StatusOr<RoleEndpoints> RoleEndpoints::Of(Participant* participant, const std::string& role) {
  const RoleTopics* r = FindRole(role);
  if (r == nullptr) {
    return InvalidArgument("no role '" + role +
                           "' in the roles table (core/dds/roles.cc): " + RoleNames());
  }
  return RoleEndpoints(participant, r);
}

Status RoleEndpoints::Take(const std::string& topic, bool publish) {
  const std::vector<std::string>& granted = publish ? role_->publish : role_->subscribe;
  if (std::find(granted.begin(), granted.end(), topic) == granted.end()) {
    return Internal("the " + role_->role + " does not " + (publish ? "publish" : "subscribe") +
                    " topic '" + topic + "' in the roles table (core/dds/roles.cc)");
  }
  std::set<std::string>& made = publish ? published_ : subscribed_;
  if (!made.insert(topic).second) {
    return Internal("the " + role_->role + " made a second " + (publish ? "writer" : "reader") +
                    " of topic '" + topic + "'");
  }
  return Status::Ok();
}

Status RoleEndpoints::AllMade() const {
  std::string missing;
  auto add = [&missing](const std::vector<std::string>& granted, const std::set<std::string>& made,
                        const char* kind) {
    for (const std::string& topic : granted) {
      if (made.count(topic) == 0) missing += (missing.empty() ? "" : ", ") + topic + " " + kind;
    }
  };
  add(role_->publish, published_, "writer");
  add(role_->subscribe, subscribed_, "reader");
  if (missing.empty()) return Status::Ok();
  return Internal("the roles table (core/dds/roles.cc) gives the " + role_->role +
                  " endpoints it never made: " + missing);
}

}  // namespace clrvis::dds
