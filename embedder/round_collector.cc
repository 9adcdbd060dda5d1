#include "embedder/round_collector.h"

#include <algorithm>
#include <cmath>

#include "core/sampling.h"

namespace clrvis {
namespace {
constexpr size_t kMaxHeld = 20000;  // frames of not-yet-opened rounds kept at most
}  // namespace

void RoundCollector::Open(uint32_t round, uint32_t wanted, uint32_t slots, Clock::time_point now) {
  if (any_round_ && round <= round_) return;  // a repeated or old request
  any_round_ = true;
  open_ = true;
  round_ = round;
  wanted_ = wanted;
  slots_ = std::max<uint32_t>(slots, 1);
  opened_at_ = now;
  frames_.clear();
  ids_.clear();
  // frames that arrived before the request: keep this round's, drop older ones
  for (auto it = future_.begin(); it != future_.end();) {
    if (it->first < round) {
      counters_.stale += it->second.size();
      future_count_ -= it->second.size();
      it = future_.erase(it);
    } else if (it->first == round) {
      for (auto& h : it->second) (void)Accept(h.id, h.state, h.png, h.reward);
      future_count_ -= it->second.size();
      it = future_.erase(it);
    } else {
      ++it;
    }
  }
}

Status RoundCollector::Add(uint32_t round, uint64_t state_id, const std::vector<float>& state,
                           const std::vector<uint8_t>& png, double oracle_reward) {
  if (any_round_ && (round < round_ || (round == round_ && !open_))) {
    ++counters_.stale;
    return FailedPrecondition("frame " + std::to_string(state_id) + " of round " +
                              std::to_string(round) + " is stale (round " + std::to_string(round_) +
                              ")");
  }
  if (!any_round_ || round > round_) {
    if (future_count_ >= kMaxHeld) {
      ++counters_.overflow;
      return Unavailable("too many frames of rounds not opened yet");
    }
    future_[round].push_back({state_id, state, png, oracle_reward});
    ++future_count_;
    ++counters_.held;
    return Status::Ok();
  }
  return Accept(state_id, state, png, oracle_reward);
}

Status RoundCollector::Accept(uint64_t state_id, const std::vector<float>& state,
                              const std::vector<uint8_t>& png, double oracle_reward) {
  if (!IsStateOfRound(state_id, round_, static_cast<int>(wanted_), static_cast<int>(slots_))) {
    ++counters_.malformed;
    return InvalidArgument("state " + std::to_string(state_id) + " is not one of the " +
                           std::to_string(wanted_) + " states of round " + std::to_string(round_));
  }
  if (ids_.count(state_id) != 0) {
    ++counters_.duplicate;
    return AlreadyExists("state " + std::to_string(state_id) + " already in this round");
  }
  bool finite = std::isfinite(oracle_reward);
  for (float v : state) finite = finite && std::isfinite(v);
  if (state.size() != static_cast<size_t>(obs_dim_) || !finite) {
    ++counters_.malformed;
    return InvalidArgument("frame " + std::to_string(state_id) + " has a state of " +
                           std::to_string(state.size()) + " values (expected " +
                           std::to_string(obs_dim_) + ", finite)");
  }
  auto image = DecodePng(png, image_size_);  // a larger header is refused undecoded
  if (!image.ok() || image->width != image_size_ || image->height != image_size_) {
    ++counters_.malformed;
    return InvalidArgument("frame " + std::to_string(state_id) + " has no decodable " +
                           std::to_string(image_size_) + "x" + std::to_string(image_size_) +
                           " PNG image");
  }
  ids_.insert(state_id);
  frames_.push_back({state_id, state, std::move(image).value(), oracle_reward});
  ++counters_.accepted;
  return Status::Ok();
}

std::vector<RoundFrame> RoundCollector::Take() {
  open_ = false;
  ids_.clear();
  // by state id: the map is the same whichever order the actors' frames arrived in
  std::sort(frames_.begin(), frames_.end(),
            [](const RoundFrame& a, const RoundFrame& b) { return a.state_id < b.state_id; });
  return std::move(frames_);
}

}  // namespace clrvis
