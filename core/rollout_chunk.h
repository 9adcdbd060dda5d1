// RolloutChunk: consecutive steps of one rollout slot (core/rollout_slot.h), stepped with one
// version of the policy, as an actor sends them to the learner (core/dds/rollout_msg.h converts
// to the RolloutChunk message), with the state the slot reached after its last row. Per step: the
// observation the action saw, the observation after the step, the action as sampled (unclipped),
// its log-probability under the policy, whether the episode ended (terminated for a terminal
// reason, truncated at its time limit), and the oracle reward of the state reached, for the logs
// only: never a training signal.
//
// An actor fills one in place (Append after Reserve allocates nothing); Clear keeps the
// capacity. Plain value type.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/rollout_slot.h"
#include "core/status.h"

namespace clrvis {

struct RolloutChunk {
  std::string actor_id;  // who stepped it (for the logs)
  uint32_t slot = 0;
  uint64_t first_step = 0;       // the slot's steps before row 0
  uint32_t episode_step = 0;     // steps of the current episode before row 0
  uint64_t policy_version = 0;   // version of the weights that produced the actions
  uint64_t sequence_number = 0;  // per-actor counter, for loss and duplicate detection
  int obs_dim = 0, act_dim = 0;
  int steps = 0;
  std::vector<float> obs, next_obs;            // steps x obs_dim
  std::vector<float> actions;                  // steps x act_dim
  std::vector<float> log_probs;                // steps
  std::vector<uint8_t> terminated, truncated;  // steps, 0 or 1
  std::vector<float> oracle_rewards;           // steps
  SlotState end;                               // the slot after the last row

  // Room for `steps` rows of these sizes without allocating.
  void Reserve(int steps, int obs_dim, int act_dim);
  // Drops the rows (keeps the capacity and the sizes).
  void Clear();
  void Append(const double* obs, const double* next_obs, const double* action, double log_prob,
              bool terminated, bool truncated, double oracle_reward);

  // The shape is (obs_dim, act_dim), every sequence has `steps` rows, the values are finite,
  // the actor id has 1..128 characters, the end state is the slot's `steps` rows on. Says what
  // is wrong.
  Status Validate(int obs_dim, int act_dim) const;
};

}  // namespace clrvis
