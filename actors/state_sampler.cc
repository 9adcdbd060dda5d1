#include "actors/state_sampler.h"

#include <algorithm>
#include <cstdio>

#include "core/image.h"

namespace clrvis {

StatusOr<std::unique_ptr<StateSampler>> StateSampler::Create(const std::string& env,
                                                             const std::string& model_file,
                                                             const RenderConfig& render,
                                                             std::string actor_id) {
  std::unique_ptr<StateSampler> s(new StateSampler(std::move(actor_id)));
  CLRVIS_ASSIGN_OR_RETURN(s->env_, Env::Create(env, model_file));
  CLRVIS_ASSIGN_OR_RETURN(s->renderer_, Renderer::Create(s->env_->model(), render.width,
                                                         render.height, s->env_->spec().camera));
  s->action_.resize(s->env_->act_dim());
  return s;
}

StateSampler::Offered StateSampler::Offer(const SampleRequest& r) {
  const int64_t round = static_cast<int64_t>(r.round);
  // repeated or old; of the current round, a higher first id asks for more states
  if (round < last_round_ || (round == last_round_ && r.first_state_id <= last_first_id_)) {
    return Offered::kOld;
  }
  if (round > last_round_) {  // a new round: what is left of the last one is not wanted
    request_.reset();
    queued_.clear();
  }
  last_round_ = round;
  last_first_id_ = r.first_state_id;
  const auto& ids = r.actor_ids;
  if (!ids.empty() && std::find(ids.begin(), ids.end(), actor_id_) == ids.end()) {
    return Offered::kNotOurs;  // another set of actors samples this
  }
  if (r.states_wanted == 0 || r.states_wanted > kMaxStatesPerActor || r.states_per_episode == 0) {
    return Offered::kInvalid;
  }
  queued_.push_back(r);
  if (!request_) StartNext();
  return Offered::kQueued;
}

void StateSampler::StartNext() {
  if (queued_.empty()) return;
  request_ = std::move(queued_.front());
  queued_.pop_front();
  const SampleRequest& r = *request_;
  const auto& ids = r.actor_ids;
  const auto it = std::find(ids.begin(), ids.end(), actor_id_);
  const int n = ids.empty() ? 1 : static_cast<int>(ids.size());
  position_ = ids.empty() ? 0 : static_cast<int>(it - ids.begin());
  share_ = SampleShare(static_cast<int>(r.states_wanted), n, position_);
  sampled_ = 0;
  rng_.seed(r.seed * 7919 + static_cast<uint64_t>(position_));
}

StatusOr<bool> StateSampler::SampleEpisode(SnapshotPolicy* policy, const FrameSink& sink) {
  if (!request_) return false;
  const SampleRequest& request = *request_;
  Env& env = *env_;
  const int length = env.spec().episode_length;
  CLRVIS_RETURN_IF_ERROR(env.Reset(rng_()));
  // the switch step T, and the steps whose states are picked (after-step states 1..length)
  const int switch_at =
      request.mixed_policy ? std::uniform_int_distribution<int>(0, length - 1)(rng_) : length;
  const int per_episode =
      std::min({static_cast<int>(request.states_per_episode), length, share_ - sampled_});
  std::vector<int> picked(length);
  for (int t = 0; t < length; ++t) picked[t] = t + 1;
  std::shuffle(picked.begin(), picked.end(), rng_);
  picked.resize(per_episode);
  std::sort(picked.begin(), picked.end());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  size_t next = 0;
  Image image;
  for (int t = 1; t <= length && next < picked.size(); ++t) {
    if (t - 1 < switch_at) {
      policy->Sample(env.obs(), &rng_, action_.data());
    } else {
      for (int j = 0; j < env.act_dim(); ++j) {
        action_[j] =
            env.action_low()[j] + unit(rng_) * (env.action_high()[j] - env.action_low()[j]);
      }
    }
    StepResult r;
    CLRVIS_RETURN_IF_ERROR(env.Step(action_.data(), &r));
    if (t != picked[next]) continue;
    ++next;
    CLRVIS_RETURN_IF_ERROR(renderer_->Render(env.data(), &image));
    LabelFrame f;
    f.round = request.round;
    f.state_id = StateId(request.first_state_id, position_, sampled_);
    f.actor_id = actor_id_;
    f.state.assign(env.obs(), env.obs() + env.obs_dim());
    f.width = image.width;
    f.height = image.height;
    CLRVIS_ASSIGN_OR_RETURN(f.image_png, EncodePng(image));
    f.oracle_reward = r.oracle_reward;
    CLRVIS_RETURN_IF_ERROR(sink(f));
    ++sampled_;
    ++frames_;
  }
  if (sampled_ >= share_) {
    std::printf("%s: round %u: %d states sampled\n", actor_id_.c_str(), request.round, sampled_);
    std::fflush(stdout);
    request_.reset();
    StartNext();
  }
  return true;
}

}  // namespace clrvis
