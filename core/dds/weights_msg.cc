#include "core/dds/weights_msg.h"

#include <algorithm>

#include "core/dds/rollout_msg.h"

namespace clrvis {
namespace {

// widths beyond this are refused by validation anyway; the clamp keeps them in int's range
int Width(uint32_t w) { return static_cast<int>(std::min<uint32_t>(w, 1u << 20)); }

}  // namespace

msg::PolicyWeights ToMessage(const PolicySnapshot& s, const RolloutOrder& rollout) {
  msg::PolicyWeights m;
  m.version(s.version);
  m.env(s.env);
  m.obs_dim(static_cast<uint32_t>(s.obs_dim));
  m.act_dim(static_cast<uint32_t>(s.act_dim));
  m.hidden(std::vector<uint32_t>(s.hidden.begin(), s.hidden.end()));
  m.activation(nn::ActivationName(s.activation));
  m.obs_norm().enabled(s.normalize_obs);
  m.obs_norm().mean(s.obs_mean);
  m.obs_norm().var(s.obs_var);
  m.obs_norm().count(s.obs_count);
  m.obs_norm().clip(s.obs_clip);
  m.params(s.params);
  m.seed(rollout.seed);
  for (const SlotWork& w : rollout.work) {
    msg::SlotWork mw;
    mw.slot(w.slot);
    mw.actor_id(w.actor_id);
    mw.steps(w.steps);
    mw.start(ToMessage(w.start));
    m.rollout().push_back(std::move(mw));
  }
  return m;
}

RolloutOrder RolloutOf(const msg::PolicyWeights& m) {
  RolloutOrder r;
  r.seed = m.seed();
  for (const msg::SlotWork& mw : m.rollout()) {
    r.work.push_back({mw.slot(), mw.actor_id(), mw.steps(), FromMessage(mw.start())});
  }
  return r;
}

StatusOr<PolicySnapshot> FromMessage(const msg::PolicyWeights& m) {
  PolicySnapshot s;
  s.version = m.version();
  s.env = m.env();
  s.obs_dim = Width(m.obs_dim());
  s.act_dim = Width(m.act_dim());
  for (uint32_t h : m.hidden()) s.hidden.push_back(Width(h));
  CLRVIS_ASSIGN_OR_RETURN(s.activation, nn::ParseActivation(m.activation()));
  s.normalize_obs = m.obs_norm().enabled();
  s.obs_mean = m.obs_norm().mean();
  s.obs_var = m.obs_norm().var();
  s.obs_count = m.obs_norm().count();
  s.obs_clip = m.obs_norm().clip();
  s.params = m.params();
  CLRVIS_RETURN_IF_ERROR(s.Validate());
  return s;
}

msg::RewardModelWeights ToMessage(const RewardNetWeights& w) {
  msg::RewardModelWeights m;
  m.version(w.version);
  m.round(w.round);
  m.obs_dim(static_cast<uint32_t>(w.spec.input));
  m.hidden(std::vector<uint32_t>(w.spec.hidden.begin(), w.spec.hidden.end()));
  m.activation(nn::ActivationName(w.spec.activation));
  m.input_mean(w.input_mean);
  m.input_std(w.input_std);
  m.params(w.params);
  m.member_params(w.member_params);
  return m;
}

StatusOr<RewardNetWeights> FromMessage(const msg::RewardModelWeights& m) {
  RewardNetWeights w;
  w.version = m.version();
  w.round = m.round();
  w.spec.input = Width(m.obs_dim());
  w.spec.output = 1;
  for (uint32_t h : m.hidden()) w.spec.hidden.push_back(Width(h));
  CLRVIS_ASSIGN_OR_RETURN(w.spec.activation, nn::ParseActivation(m.activation()));
  w.input_mean = m.input_mean();
  w.input_std = m.input_std();
  w.params = m.params();
  w.member_params = m.member_params();
  CLRVIS_RETURN_IF_ERROR(w.Validate());
  return w;
}

}  // namespace clrvis
