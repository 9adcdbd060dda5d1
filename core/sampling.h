// What a feedback round asks of the actors and what they send back, as plain values shared by
// the learner (which asks), the actors (which sample and render) and the embedder and labeler
// (which read the frames); core/dds/sampling_msg.h converts to and from the DDS messages.
//
//   SampleRequest  states wanted of a round, split between the named actors (SampleShare)
//   LabelFrame     one sampled state: its id, the state vector, the rendered image (PNG) and
//                  its oracle reward (for the simulated labelers and the logs only)
//
// State ids are unique in a run. The k-th state of the actor at position p of a request's
// actor list is first_state_id + (p << 24) + k. A round's first request starts at round << 40,
// or above every id already stored if that is higher (a round asked again after a crash cannot
// reuse one); another request of the same round (the states a lost actor owed) starts 2^32
// above the round's last one. Plain values; thread-compatible.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace clrvis {

struct SampleRequest {
  uint32_t round = 0;           // the feedback round this request opens (or adds to)
  uint32_t states_wanted = 0;   // over all its actors (2000 in the paper)
  uint64_t policy_version = 0;  // the policy to sample with
  uint64_t seed = 0;
  bool mixed_policy = true;            // switch to uniform random actions at a uniform step T
  uint32_t states_per_episode = 0;     // states picked (uniformly) from each sampled episode
  std::vector<std::string> actor_ids;  // actors taking part (empty: every actor)
  uint64_t first_state_id = 0;
  uint32_t frame_readers = 0;  // frames go out once this many readers are matched
};

struct LabelFrame {
  uint32_t round = 0;
  uint64_t state_id = 0;
  std::string actor_id;
  std::vector<float> state;  // the observation vector
  int width = 0, height = 0;
  std::vector<uint8_t> image_png;
  double oracle_reward = 0;  // for simulated labelers and evaluation only
};

// The states the actor at `position` of a list of `actors` samples of `wanted`: the first
// wanted % actors take one more, so no state is sampled twice. The actors and the learner
// (which asks the live actors for what a lost one owed) must agree on it.
inline int SampleShare(int wanted, int actors, int position) {
  return wanted / actors + (position < wanted % actors ? 1 : 0);
}

// The most states one actor samples of one request: its ids must stay below the next position's.
inline constexpr uint32_t kMaxStatesPerActor = uint32_t{1} << 24;

// The id of the k-th state of the actor at `position` of a request starting at `first_id`.
inline uint64_t StateId(uint64_t first_id, int position, int k) {
  return first_id + static_cast<uint64_t>(position) * kMaxStatesPerActor + static_cast<uint64_t>(k);
}

// The first state id of a round's first request, given the largest id stored so far.
inline uint64_t RoundFirstStateId(uint32_t round, uint64_t max_stored_id) {
  constexpr uint64_t kRequestBlock = uint64_t{1} << 32;
  const uint64_t above_stored = (max_stored_id / kRequestBlock + 1) * kRequestBlock;
  const uint64_t round_base = static_cast<uint64_t>(round) << 40;
  return round_base > above_stored ? round_base : above_stored;
}

// The first state id of another request of the round whose last request started at `first_id`.
inline uint64_t NextRequestFirstStateId(uint64_t first_id) {
  return first_id + (uint64_t{1} << 32);
}

}  // namespace clrvis
