// Environment: what PPO steps, whatever simulates it: an episode of a task (core/task_spec.h)
// with Gym semantics: Reset(), then Step() until the episode ends (truncated at the task's
// fixed length; terminated for a terminal reason, which these tasks never have). actors/env.h
// is the MuJoCo implementation; PPO in one process (learner/ppo_trainer.h) takes a factory of
// them, so the learner's library needs no simulator.
//
// Deterministic under a seed: Reset(seed) reseeds, Reset() continues the stream. SaveTo /
// LoadFrom carry everything that decides how it goes on, so a restored environment continues
// bit for bit. One Environment is used by one thread at a time.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "core/binary_io.h"
#include "core/status.h"
#include "core/task_spec.h"

namespace clrvis {

struct StepResult {
  double oracle_reward = 0;  // the paper's reward of the state reached (logging, labelers)
  bool terminated = false;   // never set by these tasks; kept apart from truncation for PPO
  bool truncated = false;    // the episode reached its task's episode_length
};

class Environment {
 public:
  virtual ~Environment() = default;

  virtual const TaskSpec& task() const = 0;
  // Starts a new episode. With a seed, reseeds first.
  virtual Status Reset(std::optional<uint64_t> seed = std::nullopt) = 0;
  // Applies action[act_dim] and reports what happened; an error means Reset() before stepping
  // again.
  virtual Status Step(const double* action, StepResult* result) = 0;
  // The current observation, task().obs_dim values.
  virtual const double* obs() const = 0;
  virtual int step_in_episode() const = 0;

  // Everything that decides how it goes on, as one part of a larger checkpoint; LoadFrom
  // changes nothing if what it reads is not a valid state of this environment.
  virtual void SaveTo(BinaryWriter* out) const = 0;
  virtual Status LoadFrom(BinaryReader* in) = 0;
};

using EnvironmentFactory = std::function<StatusOr<std::unique_ptr<Environment>>()>;

}  // namespace clrvis
