#include "learner/actor_roster.h"

namespace clrvis {

void ActorRoster::Heard(const std::string& actor_id, double now_s) {
  if (actor_id.empty() || actor_id.size() > 128) return;
  last_seen_s_[actor_id] = now_s;
}

std::vector<std::string> ActorRoster::Live(double now_s) const {
  std::vector<std::string> live;
  for (const auto& [id, seen] : last_seen_s_) {
    if (now_s - seen <= timeout_s_) live.push_back(id);
  }
  return live;
}

bool ActorRoster::IsLive(const std::string& actor_id, double now_s) const {
  const auto it = last_seen_s_.find(actor_id);
  return it != last_seen_s_.end() && now_s - it->second <= timeout_s_;
}

void ActorRoster::Suspect(const std::string& actor_id, double now_s) {
  if (actor_id.empty() || actor_id.size() > 128) return;
  suspect_since_s_.emplace(actor_id, now_s);
}

std::vector<std::string> ActorRoster::Dealable(double now_s) const {
  const std::vector<std::string> live = Live(now_s);
  std::vector<std::string> trusted;
  for (const std::string& id : live) {
    if (!IsSuspect(id)) trusted.push_back(id);
  }
  return trusted.empty() ? live : trusted;
}

std::vector<std::string> ActorRoster::OnProbation(double now_s) const {
  std::vector<std::string> live_suspects;
  size_t live = 0;
  for (const std::string& id : Live(now_s)) {
    ++live;
    if (IsSuspect(id)) live_suspects.push_back(id);
  }
  if (live_suspects.size() == live) return {};  // all suspect: they do the work itself
  return live_suspects;
}

StatusOr<bool> ActorRoster::AllHere(int expected, double now_s, double waited_s,
                                    double wait_s) const {
  const std::vector<std::string> live = Live(now_s);
  if (live.size() >= static_cast<size_t>(expected)) return true;
  if (waited_s <= wait_s) return false;
  std::string heard;
  for (const std::string& a : live) heard += (heard.empty() ? "" : ", ") + a;
  return DeadlineExceeded(
      "the run has " + std::to_string(expected) + " actors (actors.count) but after " +
      std::to_string(static_cast<int>(waited_s)) + " s (learner.actors_wait_s) " +
      std::to_string(expected - static_cast<int>(live.size())) +
      " are missing; live: " + (heard.empty() ? "none" : heard) +
      ". Start them (clrvis actor --config ... --id ID) on the run's partition");
}

}  // namespace clrvis
