// RoundCollector: gathers the LabelFrames of one feedback round for the embedder.
//
// A round opens when the embedder learns of it (its SampleRequest: round, states wanted, sample
// slots). Frames of older rounds are stale and dropped; a repeated state id is dropped; a frame
// whose id is not one of the round's states (core/sampling.h), whose image does not decode, or
// whose size or state is wrong, is malformed and dropped; frames of a round not opened yet are
// held (up to a bound) until it opens. The round is ready when every wanted frame is in; with
// a `timeout` (zero: none), also when it has passed since the round opened with at least
// `minimum` frames (a map of part of the round: the run is not repeatable then). Counters say
// what happened. Pure logic, no DDS; not thread-safe.
#pragma once

#include <chrono>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/status.h"

namespace clrvis {

struct RoundFrame {
  uint64_t state_id = 0;
  std::vector<float> state;
  Image image;
  double oracle_reward = 0;  // carried for the labeler; the embedder never uses it
};

struct RoundCounters {
  uint64_t accepted = 0, stale = 0, duplicate = 0, malformed = 0, held = 0, overflow = 0;
};

class RoundCollector {
 public:
  using Clock = std::chrono::steady_clock;
  RoundCollector(int image_size, int obs_dim, std::chrono::milliseconds timeout, size_t minimum)
      : image_size_(image_size), obs_dim_(obs_dim), timeout_(timeout), minimum_(minimum) {}

  // Opens round `round` of `wanted` states from `slots` sample slots (ignored unless newer than
  // the current one).
  void Open(uint32_t round, uint32_t wanted, uint32_t slots, Clock::time_point now);
  // Offers one frame; returns OK if accepted, else why not (counted).
  Status Add(uint32_t round, uint64_t state_id, const std::vector<float>& state,
             const std::vector<uint8_t>& png, double oracle_reward);

  bool open() const { return open_; }
  uint32_t round() const { return round_; }
  uint32_t wanted() const { return wanted_; }
  size_t have() const { return frames_.size(); }
  bool Complete() const { return open_ && frames_.size() >= wanted_; }
  bool TimedOut(Clock::time_point now) const {
    return open_ && timeout_.count() > 0 && now - opened_at_ >= timeout_ &&
           frames_.size() >= minimum_;
  }
  // Hands over the round's frames (in state-id order, whatever order they arrived in) and
  // closes it.
  std::vector<RoundFrame> Take();
  const RoundCounters& counters() const { return counters_; }

 private:
  Status Accept(uint64_t state_id, const std::vector<float>& state, const std::vector<uint8_t>& png,
                double oracle_reward);

  int image_size_, obs_dim_;
  std::chrono::milliseconds timeout_;
  size_t minimum_;
  bool open_ = false;
  bool any_round_ = false;
  uint32_t round_ = 0, wanted_ = 0, slots_ = 1;
  Clock::time_point opened_at_;
  std::vector<RoundFrame> frames_;
  std::set<uint64_t> ids_;
  struct Held {
    uint64_t id;
    std::vector<float> state;
    std::vector<uint8_t> png;
    double reward;
  };
  std::map<uint32_t, std::vector<Held>> future_;
  size_t future_count_ = 0;
  RoundCounters counters_;
};

}  // namespace clrvis
