#include "learner/round_states.h"

#include "core/sampling.h"

namespace clrvis {

void RoundStates::ClearRequests() {
  asked_.clear();
  owed_ = 0;
  requests_ = 0;
}

void RoundStates::Clear() {
  ClearRequests();
  frames_.clear();
  last_first_id_ = 0;
}

void RoundStates::Asked(const std::vector<std::string>& actors, int wanted, uint64_t first_id) {
  const int n = static_cast<int>(actors.size());
  for (int k = 0; k < n; ++k) asked_[actors[k]] += SampleShare(wanted, n, k);
  last_first_id_ = first_id;
  ++requests_;
}

void RoundStates::Add(uint64_t state_id, Frame frame) { frames_[state_id] = std::move(frame); }

std::vector<RoundStates::Quiet> RoundStates::MarkQuiet(
    const std::function<bool(const std::string&)>& is_live) {
  std::map<std::string, int> received;
  for (const auto& [id, frame] : frames_) ++received[frame.actor];
  std::vector<Quiet> quiet;
  for (auto& [actor, share] : asked_) {
    const int got = received[actor];
    if (got >= share || is_live(actor)) continue;
    quiet.push_back({actor, got, share});
    owed_ += share - got;
    share = got;
  }
  return quiet;
}

int RoundStates::TakeOwed() {
  const int owed = owed_;
  owed_ = 0;
  return owed;
}

}  // namespace clrvis
