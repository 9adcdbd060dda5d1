#include "learner/actor_roster.h"

#include <algorithm>

namespace clrvis {

void ActorRoster::Heard(const std::string& actor_id, uint64_t envs, double now_s) {
  if (actor_id.empty() || actor_id.size() > 128) return;
  Actor& a = actors_[actor_id];
  a.last_seen_s = now_s;
  a.envs = static_cast<int>(std::clamp<uint64_t>(envs, 1, 256));
}

std::vector<std::string> ActorRoster::Live(double now_s, int* envs) const {
  std::vector<std::string> live;
  int total = 0;
  for (const auto& [id, a] : actors_) {
    if (now_s - a.last_seen_s <= timeout_s_) {
      live.push_back(id);
      total += a.envs;
    }
  }
  if (envs != nullptr) *envs = total;
  return live;
}

bool ActorRoster::IsLive(const std::string& actor_id, double now_s) const {
  const auto it = actors_.find(actor_id);
  return it != actors_.end() && now_s - it->second.last_seen_s <= timeout_s_;
}

}  // namespace clrvis
