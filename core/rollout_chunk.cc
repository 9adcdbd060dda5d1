#include "core/rollout_chunk.h"

#include <cmath>

namespace clrvis {
namespace {

bool AllFinite(const std::vector<float>& v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

void RolloutChunk::Reserve(int n, int obs_size, int act_size) {
  obs_dim = obs_size;
  act_dim = act_size;
  const size_t rows = static_cast<size_t>(n);
  obs.reserve(rows * obs_size);
  next_obs.reserve(rows * obs_size);
  actions.reserve(rows * act_size);
  log_probs.reserve(rows);
  terminated.reserve(rows);
  truncated.reserve(rows);
  oracle_rewards.reserve(rows);
}

void RolloutChunk::Clear() {
  steps = 0;
  obs.clear();
  next_obs.clear();
  actions.clear();
  log_probs.clear();
  terminated.clear();
  truncated.clear();
  oracle_rewards.clear();
}

void RolloutChunk::Append(const double* observation, const double* next_observation,
                          const double* action, double log_prob, bool episode_terminated,
                          bool episode_truncated, double oracle_reward) {
  for (int k = 0; k < obs_dim; ++k) obs.push_back(static_cast<float>(observation[k]));
  for (int k = 0; k < obs_dim; ++k) next_obs.push_back(static_cast<float>(next_observation[k]));
  for (int k = 0; k < act_dim; ++k) actions.push_back(static_cast<float>(action[k]));
  log_probs.push_back(static_cast<float>(log_prob));
  terminated.push_back(episode_terminated ? 1 : 0);
  truncated.push_back(episode_truncated ? 1 : 0);
  oracle_rewards.push_back(static_cast<float>(oracle_reward));
  ++steps;
}

Status RolloutChunk::Validate(int want_obs_dim, int want_act_dim) const {
  if (obs_dim != want_obs_dim || act_dim != want_act_dim) {
    return InvalidArgument("chunk of " + actor_id + " is for obs/act " + std::to_string(obs_dim) +
                           "/" + std::to_string(act_dim) + ", the policy has " +
                           std::to_string(want_obs_dim) + "/" + std::to_string(want_act_dim));
  }
  const size_t n = steps > 0 ? static_cast<size_t>(steps) : 0;
  if (steps <= 0 || obs.size() != n * obs_dim || next_obs.size() != n * obs_dim ||
      actions.size() != n * act_dim || log_probs.size() != n || terminated.size() != n ||
      truncated.size() != n || oracle_rewards.size() != n) {
    return InvalidArgument("chunk " + std::to_string(sequence_number) + " of " + actor_id +
                           ": sequence sizes do not match its " + std::to_string(steps) + " steps");
  }
  if (!AllFinite(obs) || !AllFinite(next_obs) || !AllFinite(actions) || !AllFinite(log_probs)) {
    return InvalidArgument("chunk " + std::to_string(sequence_number) + " of " + actor_id +
                           " has non-finite values");
  }
  if (actor_id.empty() || actor_id.size() > 128) {
    return InvalidArgument("chunk with an actor id of " + std::to_string(actor_id.size()) +
                           " characters");
  }
  if (end.slot != slot || end.steps != first_step + n || !end.started ||
      end.physics.size() > 4096) {
    return InvalidArgument("chunk " + std::to_string(sequence_number) + " of " + actor_id +
                           ": its end state is not slot " + std::to_string(slot) + " " +
                           std::to_string(n) + " steps on");
  }
  for (double x : end.physics) {
    if (!std::isfinite(x)) {
      return InvalidArgument("chunk " + std::to_string(sequence_number) + " of " + actor_id +
                             " ends in a non-finite state");
    }
  }
  return Status::Ok();
}

}  // namespace clrvis
