// Rollout slots: a run's rollouts are made by E = actors.count x actors.envs environment
// streams, the slots, each with its own environment (reset for its k-th episode with the seed
// SeedOf(run seed, "reset", {slot, k})) and its own action noise (StreamRng(SeedOf(run seed,
// "actions", {slot})), core/random.h), whichever actor process steps it. The learner keeps every
// slot's state (SlotState: what the environment's physics is, how far the slot has stepped);
// with each policy it says which actor steps which slot how far, from which state (SlotWork),
// and each chunk an actor sends carries the state the slot reached. An actor restores a slot
// from the learner's state before it steps it, so a rollout's bytes do not depend on which
// actor made it, how many there were, or whether one died on the way. Plain values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/binary_io.h"

namespace clrvis {

struct SlotState {
  uint32_t slot = 0;
  uint64_t steps = 0;           // env steps the slot has made in the run
  uint64_t episode = 0;         // the episode it is in (0 before the first reset)
  uint32_t episode_step = 0;    // steps of that episode so far
  bool started = false;         // false: its first episode is still to be reset
  std::vector<double> physics;  // the environment's state (actors/env.h Physics())
  uint64_t rng_position = 0;    // numbers drawn from the slot's action stream

  bool operator==(const SlotState& o) const {
    return slot == o.slot && steps == o.steps && episode == o.episode &&
           episode_step == o.episode_step && started == o.started && physics == o.physics &&
           rng_position == o.rng_position;
  }
};

// `steps` steps of `slot` from `start`, by the actor `actor_id`.
struct SlotWork {
  uint32_t slot = 0;
  std::string actor_id;
  uint32_t steps = 0;
  SlotState start;

  bool operator==(const SlotWork& o) const {
    return slot == o.slot && actor_id == o.actor_id && steps == o.steps && start == o.start;
  }
};

// What a policy's publication asks of the actors: the run's seed and the slots to step.
struct RolloutOrder {
  uint64_t seed = 0;
  std::vector<SlotWork> work;  // none: hold still
};

// A run has at most 64 actors x 256 envs slots (core/config.cc's bounds); work naming another
// slot, or more steps than an int holds, comes from no learner of a valid run.
inline constexpr uint32_t kMaxSlots = 64 * 256;
inline constexpr uint32_t kMaxSlotSteps = uint32_t{1} << 30;

// The state a fresh slot starts in.
inline SlotState FreshSlot(uint32_t slot) {
  SlotState s;
  s.slot = slot;
  return s;
}

// A slot's state as one part of a checkpoint.
inline void WriteSlotState(BinaryWriter* w, const SlotState& s) {
  w->U64(s.slot);
  w->U64(s.steps);
  w->U64(s.episode);
  w->U64(s.episode_step);
  w->U64(s.started ? 1 : 0);
  w->F64Vec(s.physics);
  w->U64(s.rng_position);
}
inline SlotState ReadSlotState(BinaryReader* r) {
  SlotState s;
  s.slot = static_cast<uint32_t>(r->U64());
  s.steps = r->U64();
  s.episode = r->U64();
  s.episode_step = static_cast<uint32_t>(r->U64());
  s.started = r->U64() != 0;
  s.physics = r->F64s();
  s.rng_position = r->U64();
  return s;
}

}  // namespace clrvis
