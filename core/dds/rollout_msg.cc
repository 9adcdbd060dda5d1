#include "core/dds/rollout_msg.h"

#include <algorithm>

namespace clrvis {
namespace {

// sizes beyond int's range are refused by validation anyway
int Size(uint32_t n) { return static_cast<int>(std::min<uint32_t>(n, 1u << 30)); }

}  // namespace

msg::RolloutChunk ToMessage(const RolloutChunk& c) {
  msg::RolloutChunk m;
  m.actor_id(c.actor_id);
  m.slot(c.slot);
  m.first_step(c.first_step);
  m.episode_step(c.episode_step);
  m.policy_version(c.policy_version);
  m.sequence_number(c.sequence_number);
  m.obs_dim(static_cast<uint32_t>(c.obs_dim));
  m.act_dim(static_cast<uint32_t>(c.act_dim));
  m.steps(static_cast<uint32_t>(c.steps));
  m.obs(c.obs);
  m.next_obs(c.next_obs);
  m.actions(c.actions);
  m.log_probs(c.log_probs);
  m.terminated(c.terminated);
  m.truncated(c.truncated);
  m.oracle_rewards(c.oracle_rewards);
  m.end(ToMessage(c.end));
  return m;
}

RolloutChunk FromMessage(const msg::RolloutChunk& m) {
  RolloutChunk c;
  c.actor_id = m.actor_id();
  c.slot = m.slot();
  c.first_step = m.first_step();
  c.episode_step = m.episode_step();
  c.policy_version = m.policy_version();
  c.sequence_number = m.sequence_number();
  c.obs_dim = Size(m.obs_dim());
  c.act_dim = Size(m.act_dim());
  c.steps = Size(m.steps());
  c.obs = m.obs();
  c.next_obs = m.next_obs();
  c.actions = m.actions();
  c.log_probs = m.log_probs();
  c.terminated = m.terminated();
  c.truncated = m.truncated();
  c.oracle_rewards = m.oracle_rewards();
  c.end = FromMessage(m.end());
  return c;
}

msg::SlotState ToMessage(const SlotState& s) {
  msg::SlotState m;
  m.slot(s.slot);
  m.steps(s.steps);
  m.episode(s.episode);
  m.episode_step(s.episode_step);
  m.started(s.started);
  m.physics(s.physics);
  m.rng_position(s.rng_position);
  return m;
}

SlotState FromMessage(const msg::SlotState& m) {
  SlotState s;
  s.slot = m.slot();
  s.steps = m.steps();
  s.episode = m.episode();
  s.episode_step = m.episode_step();
  s.started = m.started();
  s.physics = m.physics();
  s.rng_position = m.rng_position();
  return s;
}

}  // namespace clrvis
