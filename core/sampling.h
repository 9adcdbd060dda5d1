// What a feedback round asks of the actors and what they send back, as plain values shared by
// the learner (which asks), the actors (which sample and render) and the embedder and labeler
// (which read the frames); core/dds/sampling_msg.h converts to and from the DDS messages.
//
//   SampleRequest  a round's states: `slots` sample slots, slot k sampling
//                  SampleShare(states_wanted, slots, k) states from mixed-policy episodes of its
//                  own random stream (SeedOf(seed, "sample", {k})), which actor samples which
//                  slot (work); a later request of the round (a higher `request`: the learner
//                  numbers them over its sessions) hands a lost actor's slots on
//   LabelFrame     one sampled state: its id, the state vector, the rendered image (PNG) and
//                  its oracle reward (for the simulated labelers and the logs only)
//
// State ids are unique in a run and say where the state comes from, not who sampled it: the
// j-th state of sample slot k of round r is (r << 40) + (k << 24) + j. A round asked again
// (after a crash, or a slot handed on) gives the same states the same ids. Plain values;
// thread-compatible.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace clrvis {

struct SampleWork {
  SampleWork() = default;
  SampleWork(uint32_t slot_, std::string actor_id_, std::string identity_ = "")
      : slot(slot_), actor_id(std::move(actor_id_)), identity(std::move(identity_)) {}

  uint32_t slot = 0;
  std::string actor_id;
  // under DDS Security, the identity the learner holds actor_id bound to (core/actor_identities.h);
  // "" without: the embedder's and labeler's frame gates take the slot's frames under it only
  std::string identity;

  bool operator==(const SampleWork& o) const {
    return slot == o.slot && actor_id == o.actor_id && identity == o.identity;
  }
};

struct SampleRequest {
  uint32_t round = 0;                 // the feedback round this request opens (or adds to)
  uint64_t request = 0;               // increasing in the run: a later request of the round wins
  uint32_t states_wanted = 0;         // over all slots (2000 in the paper)
  uint32_t slots = 0;                 // the round's sample slots
  uint64_t policy_version = 0;        // the policy to sample with
  uint64_t seed = 0;                  // the round's
  bool mixed_policy = true;           // switch to uniform random actions at a uniform step T
  uint32_t states_per_episode = 0;    // states picked (uniformly) from each sampled episode
  std::vector<SampleWork> work;       // which actor samples which slot
  uint32_t frame_readers = 0;         // frames go out once this many readers are matched
  uint64_t reward_model_version = 0;  // the reward model the round's map joins (0: none yet)
  bool random_policy = false;         // uniform random actions from the first step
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

// The states sample slot `slot` of `slots` samples of `wanted`: the first wanted % slots take
// one more. (The same split serves a rollout's steps among its rollout slots.)
inline int SampleShare(int wanted, int slots, int slot) {
  return wanted / slots + (slot < wanted % slots ? 1 : 0);
}

// The most states one sample slot gives: its ids stay below the next slot's.
inline constexpr uint32_t kMaxStatesPerSlot = uint32_t{1} << 24;

// The id of the j-th state of sample slot `slot` of round `round`.
inline uint64_t StateId(uint32_t round, uint32_t slot, uint32_t j) {
  return (static_cast<uint64_t>(round) << 40) + static_cast<uint64_t>(slot) * kMaxStatesPerSlot + j;
}

// Where a state id says its state comes from.
struct StatePlace {
  uint64_t round = 0;
  uint32_t slot = 0, j = 0;
};
inline StatePlace PlaceOf(uint64_t state_id) {
  return {state_id >> 40, static_cast<uint32_t>((state_id >> 24) & 0xffff),
          static_cast<uint32_t>(state_id & (kMaxStatesPerSlot - 1))};
}

// Whether `state_id` is one of the states of round `round` of `wanted` states from `slots`
// sample slots.
inline bool IsStateOfRound(uint64_t state_id, uint32_t round, int wanted, int slots) {
  const StatePlace p = PlaceOf(state_id);
  return p.round == round && p.slot < static_cast<uint32_t>(slots) &&
         p.j < static_cast<uint32_t>(SampleShare(wanted, slots, static_cast<int>(p.slot)));
}

}  // namespace clrvis
