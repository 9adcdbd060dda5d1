#include "core/actor_identities.h"

namespace clrvis {

bool ActorIdentities::Claim(const std::string& actor_id, const std::string& identity) {
  if (identity.empty()) return true;
  const auto it = owner_.find(actor_id);
  if (it == owner_.end()) {
    if (owner_.size() >= kMaxActors) {
      ++refused_;
      return false;
    }
    owner_.emplace(actor_id, identity);
    return true;
  }
  if (it->second == identity) return true;
  ++refused_;
  return false;
}

bool ActorIdentities::Speaks(const std::string& actor_id, const std::string& identity) {
  if (identity.empty()) return true;
  const auto it = owner_.find(actor_id);
  if (it != owner_.end() && it->second == identity) return true;
  ++refused_;
  return false;
}

}  // namespace clrvis
