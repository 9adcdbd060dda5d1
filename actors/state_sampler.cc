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
  if (round < last_round_ || (round == last_round_ && r.request <= last_request_)) {
    return Offered::kOld;  // repeated or old
  }
  if (round > last_round_)
    jobs_.clear();  // a new round: what is left of the last one is not wanted
  last_round_ = round;
  last_request_ = r.request;
  if (r.states_wanted == 0 || r.slots == 0 || r.slots > (1u << 16) ||
      r.states_wanted / r.slots >= kMaxStatesPerSlot || r.states_per_episode == 0) {
    return Offered::kInvalid;
  }
  bool ours = false;
  for (const SampleWork& w : r.work) {
    if (w.actor_id != actor_id_) continue;
    ours = true;
    if (w.slot >= r.slots || Queued(w.slot)) continue;  // out of range, or being sampled
    Job job;
    job.request = r;
    job.request.work.clear();  // what the job needs of it is its slot
    job.slot = w.slot;
    job.share = static_cast<uint32_t>(SampleShare(
        static_cast<int>(r.states_wanted), static_cast<int>(r.slots), static_cast<int>(w.slot)));
    job.rng = StreamRng(SeedOf(r.seed, "sample", {w.slot}));
    if (job.share > 0) jobs_.push_back(std::move(job));
  }
  return ours ? Offered::kQueued : Offered::kNotOurs;
}

bool StateSampler::Queued(uint32_t slot) const {
  for (const Job& job : jobs_) {
    if (job.slot == slot) return true;
  }
  return false;
}

StatusOr<bool> StateSampler::SampleEpisode(SnapshotPolicy* policy, const FrameSink& sink) {
  if (jobs_.empty()) return false;
  Job& job = jobs_.front();
  const SampleRequest& request = job.request;
  StreamRng& rng = job.rng;
  Env& env = *env_;
  const int length = env.spec().episode_length;
  CLRVIS_RETURN_IF_ERROR(env.Reset(rng()));
  // the switch step T, and the steps whose states are picked (after-step states 1..length)
  const int switch_at = request.random_policy ? 0
                        : request.mixed_policy
                            ? std::uniform_int_distribution<int>(0, length - 1)(rng)
                            : length;
  const int per_episode = std::min({static_cast<int>(request.states_per_episode), length,
                                    static_cast<int>(job.share - job.sampled)});
  std::vector<int> picked(length);
  for (int t = 0; t < length; ++t) picked[t] = t + 1;
  std::shuffle(picked.begin(), picked.end(), rng);
  picked.resize(per_episode);
  std::sort(picked.begin(), picked.end());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  size_t next = 0;
  Image image;
  for (int t = 1; t <= length && next < picked.size(); ++t) {
    if (t - 1 < switch_at) {
      policy->Sample(env.obs(), &rng, action_.data());
    } else {
      for (int j = 0; j < env.act_dim(); ++j) {
        action_[j] = env.action_low()[j] + unit(rng) * (env.action_high()[j] - env.action_low()[j]);
      }
    }
    StepResult r;
    CLRVIS_RETURN_IF_ERROR(env.Step(action_.data(), &r));
    if (t != picked[next]) continue;
    ++next;
    CLRVIS_RETURN_IF_ERROR(renderer_->Render(env.data(), &image));
    LabelFrame f;
    f.round = request.round;
    f.state_id = StateId(request.round, job.slot, job.sampled);
    f.actor_id = actor_id_;
    f.state.assign(env.obs(), env.obs() + env.obs_dim());
    f.width = image.width;
    f.height = image.height;
    CLRVIS_ASSIGN_OR_RETURN(f.image_png, EncodePng(image));
    f.oracle_reward = r.oracle_reward;
    CLRVIS_RETURN_IF_ERROR(sink(f));
    ++job.sampled;
    ++frames_;
  }
  if (job.sampled >= job.share) {
    std::printf("%s: round %u: slot %u's %u states sampled\n", actor_id_.c_str(), request.round,
                job.slot, job.sampled);
    std::fflush(stdout);
    jobs_.pop_front();
  }
  return true;
}

}  // namespace clrvis
