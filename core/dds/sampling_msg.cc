#include "core/dds/sampling_msg.h"

namespace clrvis {

msg::SampleRequest ToMessage(const SampleRequest& r) {
  msg::SampleRequest m;
  m.round(r.round);
  m.states_wanted(r.states_wanted);
  m.policy_version(r.policy_version);
  m.seed(r.seed);
  m.mixed_policy(r.mixed_policy);
  m.states_per_episode(r.states_per_episode);
  m.actor_ids(r.actor_ids);
  m.first_state_id(r.first_state_id);
  m.frame_readers(r.frame_readers);
  return m;
}

SampleRequest FromMessage(const msg::SampleRequest& m) {
  SampleRequest r;
  r.round = m.round();
  r.states_wanted = m.states_wanted();
  r.policy_version = m.policy_version();
  r.seed = m.seed();
  r.mixed_policy = m.mixed_policy();
  r.states_per_episode = m.states_per_episode();
  r.actor_ids = m.actor_ids();
  r.first_state_id = m.first_state_id();
  r.frame_readers = m.frame_readers();
  return r;
}

msg::LabelFrame ToMessage(const LabelFrame& f) {
  msg::LabelFrame m;
  m.round(f.round);
  m.state_id(f.state_id);
  m.actor_id(f.actor_id);
  m.state(f.state);
  m.width(static_cast<uint16_t>(f.width));
  m.height(static_cast<uint16_t>(f.height));
  m.image_png(f.image_png);
  m.oracle_reward(f.oracle_reward);
  return m;
}

LabelFrame FromMessage(const msg::LabelFrame& m) {
  LabelFrame f;
  f.round = m.round();
  f.state_id = m.state_id();
  f.actor_id = m.actor_id();
  f.state = m.state();
  f.width = m.width();
  f.height = m.height();
  f.image_png = m.image_png();
  f.oracle_reward = m.oracle_reward();
  return f;
}

}  // namespace clrvis
