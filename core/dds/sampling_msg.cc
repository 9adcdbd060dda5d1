#include "core/dds/sampling_msg.h"

namespace clrvis {

msg::SampleRequest ToMessage(const SampleRequest& r) {
  msg::SampleRequest m;
  m.round(r.round);
  m.request(r.request);
  m.states_wanted(r.states_wanted);
  m.slots(r.slots);
  m.policy_version(r.policy_version);
  m.seed(r.seed);
  m.mixed_policy(r.mixed_policy);
  m.states_per_episode(r.states_per_episode);
  for (const SampleWork& w : r.work) {
    msg::SampleWork mw;
    mw.slot(w.slot);
    mw.actor_id(w.actor_id);
    mw.identity(w.identity);
    m.work().push_back(std::move(mw));
  }
  m.frame_readers(r.frame_readers);
  m.reward_model_version(r.reward_model_version);
  m.random_policy(r.random_policy);
  return m;
}

SampleRequest FromMessage(const msg::SampleRequest& m) {
  SampleRequest r;
  r.round = m.round();
  r.request = m.request();
  r.states_wanted = m.states_wanted();
  r.slots = m.slots();
  r.policy_version = m.policy_version();
  r.seed = m.seed();
  r.mixed_policy = m.mixed_policy();
  r.states_per_episode = m.states_per_episode();
  for (const msg::SampleWork& mw : m.work()) {
    r.work.push_back({mw.slot(), mw.actor_id(), mw.identity()});
  }
  r.frame_readers = m.frame_readers();
  r.reward_model_version = m.reward_model_version();
  r.random_policy = m.random_policy();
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
