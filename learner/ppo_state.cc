#include "learner/ppo_state.h"

namespace clrvis {

void PpoState::Write(BinaryWriter* w, const nn::VecX<float>& params, nn::Adam<float>& adam,
                     const ObsNormalizer& obs, const RewardScaler& rewards) {
  w->F32Vec(params);
  w->F32Vec(adam.m());
  w->F32Vec(adam.v());
  w->I64(adam.step());
  const RunningMeanStd& o = obs.stats();
  w->F64Vec(o.mean);
  w->F64Vec(o.var);
  w->F64(o.count);
  w->F64Vec(rewards.stats().mean);
  w->F64Vec(rewards.stats().var);
  w->F64(rewards.stats().count);
}

void PpoState::Read(BinaryReader* r, size_t num_params, int obs_dim) {
  params.resize(num_params);
  adam_m.resize(static_cast<Eigen::Index>(num_params));
  adam_v.resize(static_cast<Eigen::Index>(num_params));
  r->F32sInto(params.data(), params.size(), "parameters");
  r->F32sInto(adam_m.data(), num_params, "Adam first moments");
  r->F32sInto(adam_v.data(), num_params, "Adam second moments");
  adam_step = r->I64();
  obs = RunningMeanStd(obs_dim);
  returns = RunningMeanStd(1);
  r->F64sInto(obs.mean.data(), obs.mean.size(), "observation mean");
  r->F64sInto(obs.var.data(), obs.var.size(), "observation variance");
  obs.count = r->F64();
  r->F64sInto(returns.mean.data(), 1, "return mean");
  r->F64sInto(returns.var.data(), 1, "return variance");
  returns.count = r->F64();
}

void PpoState::Apply(nn::VecX<float>* p, nn::Adam<float>* adam, ObsNormalizer* o,
                     RewardScaler* rewards) const {
  *p = Eigen::Map<const nn::VecX<float>>(params.data(), p->size());
  adam->m() = adam_m;
  adam->v() = adam_v;
  adam->step() = adam_step;
  o->stats() = obs;
  rewards->stats() = returns;
}

PolicySnapshot MakePolicySnapshot(uint64_t version, const std::string& env,
                                  const ActorCritic<float>& agent, const PpoConfig& ppo,
                                  const ObsNormalizer& obs, const float* params) {
  PolicySnapshot s;
  s.version = version;
  s.env = env;
  s.obs_dim = agent.actor().spec().input;
  s.act_dim = agent.actor().spec().output;
  s.hidden = ppo.hidden;
  s.activation = agent.actor().spec().activation;
  s.normalize_obs = ppo.normalize_obs;
  const RunningMeanStd& o = obs.stats();
  s.obs_mean.assign(o.mean.data(), o.mean.data() + o.mean.size());
  s.obs_var.assign(o.var.data(), o.var.data() + o.var.size());
  s.obs_count = o.count;
  s.obs_clip = obs.clip();
  s.params.assign(params, params + agent.NumPolicyParams());
  return s;
}

}  // namespace clrvis
