#include "learner/round_states.h"

#include "core/sampling.h"

namespace clrvis {

void RoundStates::Begin(uint32_t round, int slots, int wanted) {
  if (round != round_) frames_.clear();
  round_ = round;
  wanted_ = wanted;
  share_.assign(static_cast<size_t>(slots), 0);
  for (int k = 0; k < slots; ++k) share_[k] = SampleShare(wanted, slots, k);
  received_.assign(static_cast<size_t>(slots), 0);
  for (auto it = frames_.begin(); it != frames_.end();) {
    if (IsStateOfRound(it->first, round, wanted, slots)) {
      ++received_[PlaceOf(it->first).slot];
      ++it;
    } else {
      it = frames_.erase(it);
    }
  }
  requests_ = 0;
}

void RoundStates::Clear() {
  frames_.clear();
  share_.clear();
  received_.clear();
  requests_ = 0;
}

bool RoundStates::AllComplete() const {
  for (size_t k = 0; k < share_.size(); ++k) {
    if (received_[k] < share_[k]) return false;
  }
  return !share_.empty();
}

bool RoundStates::Add(uint64_t state_id, Frame frame) {
  if (share_.empty() || !IsStateOfRound(state_id, round_, wanted_, slots())) {
    return false;  // not a state this round asks for
  }
  const uint32_t slot = PlaceOf(state_id).slot;
  // a state's frame is the same whoever sends it: the first one counts
  if (frames_.try_emplace(state_id, std::move(frame)).second) ++received_[slot];
  return true;
}

}  // namespace clrvis
