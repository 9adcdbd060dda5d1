// Env: one MuJoCo simulation of an EnvSpec, the Environment (core/environment.h) the actors and
// the oracle's PPO step: Reset(), then Step() until the episode reaches its fixed length
// (truncated; these tasks never terminate early).
//
// The model is loaded once (built-in MJCF or a file) and is const afterwards; the data is the
// env's own. Reset and step are deterministic under a seed: Reset(seed) reseeds the reset-noise
// generator, Reset() continues its stream. Every MuJoCo error or warning becomes a Status, never
// a process exit. One Env is used by one thread at a time.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "actors/env_spec.h"
#include "core/environment.h"
#include "core/status.h"

namespace clrvis {

// Everything that decides how an Env goes on: physics (time, qpos, qvel, act, the solver's
// warm start, ctrl), the step within the episode and the reset-noise generator. Restoring a
// snapshot continues the env bit for bit.
struct EnvSnapshot {
  std::vector<double> physics;
  int step = 0;
  bool needs_reset = true;
  std::string rng;  // std::mt19937_64 state as text
};

class Env : public Environment {
 public:
  // `model_file` empty: the built-in model of the spec.
  static StatusOr<std::unique_ptr<Env>> Create(const std::string& env_name,
                                               const std::string& model_file = "");
  ~Env() override;
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;

  // Starts a new episode. With a seed, reseeds first.
  Status Reset(std::optional<uint64_t> seed = std::nullopt) override;

  // Applies action[act_dim] (clipped to the actuator range) for frame_skip physics steps.
  // A MuJoCo warning during the step (unstable simulation) is an error; Reset() before
  // stepping again.
  Status Step(const double* action, StepResult* result) override;

  // Puts the simulation in the state (qpos[nq], qvel[nv]) and recomputes the observation;
  // the episode goes on from there. For tests and for re-rendering a recorded state.
  Status SetState(const double* qpos, const double* qvel);

  EnvSnapshot Snapshot() const;
  Status Restore(const EnvSnapshot& snapshot);
  // The physics alone (a snapshot's `physics`), and putting it back mid-episode, at
  // `step_in_episode`: a rollout slot's state (core/rollout_slot.h). The reset-noise generator
  // is left as it is (a slot reseeds it for every episode).
  std::vector<double> Physics() const;
  // The same into *out, reusing its memory (no allocation once it has the size).
  void PhysicsInto(std::vector<double>* out) const;
  Status SetPhysics(const std::vector<double>& physics, int step_in_episode);
  // The snapshot's fields, in a checkpoint.
  void SaveTo(BinaryWriter* out) const override;
  Status LoadFrom(BinaryReader* in) override;

  // The current observation, obs_dim values.
  const double* obs() const override { return obs_.data(); }
  double OracleReward() const { return spec_->oracle_reward(obs_.data()); }

  const TaskSpec& task() const override { return *spec_; }
  const EnvSpec& spec() const { return *spec_; }
  int obs_dim() const { return spec_->obs_dim; }
  int act_dim() const { return spec_->act_dim; }
  int step_in_episode() const override { return step_; }
  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  // Lower / upper actuator control limits, act_dim each.
  const std::vector<double>& action_low() const { return action_low_; }
  const std::vector<double>& action_high() const { return action_high_; }

 private:
  Env(const EnvSpec* spec, mjModel* model, mjData* data);

  const EnvSpec* spec_;
  mjModel* model_;
  mjData* data_;
  std::mt19937_64 rng_;
  std::vector<double> obs_;
  std::vector<double> action_low_, action_high_;
  int step_ = 0;
  bool needs_reset_ = true;
};

// Makes Envs of `env_name` (from `model_file`, or the built-in model), for PPO in one process.
EnvironmentFactory EnvFactory(const std::string& env_name, const std::string& model_file = "");

// Loads an MJCF model from a file or, with an empty path, the built-in one of `spec`.
StatusOr<mjModel*> LoadModel(const EnvSpec& spec, const std::string& model_file);

}  // namespace clrvis
