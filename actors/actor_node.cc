#include "actors/actor_node.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "actors/image.h"
#include "core/sample_share.h"
#include "core/dds/node_status.h"

namespace clrvis {
namespace {

using Clock = std::chrono::steady_clock;

// the slice of env steps between two polls of DDS: short enough that new weights, requests
// and Stop() are seen within a few milliseconds
constexpr int kStepSlice = 256;

}  // namespace

ActorNode::ActorNode(const ActorNodeOptions& options)
    : options_(options), rng_(options.seed), sample_rng_(options.seed ^ 0x5eedu) {}

ActorNode::~ActorNode() = default;

StatusOr<std::unique_ptr<ActorNode>> ActorNode::Create(const ActorNodeOptions& o) {
  if (o.envs < 1 || o.envs > 256) {
    return InvalidArgument("actor envs must be 1..256, not " + std::to_string(o.envs));
  }
  if (o.max_chunk_steps < 1) return InvalidArgument("max_chunk_steps must be >= 1");
  std::unique_ptr<ActorNode> node(new ActorNode(o));
  for (int e = 0; e < o.envs; ++e) {
    Stream s;
    CLRVIS_ASSIGN_OR_RETURN(s.env, Env::Create(o.env, o.model_file));
    CLRVIS_RETURN_IF_ERROR(s.env->Reset(o.seed * 1000 + static_cast<uint64_t>(e)));
    node->streams_.push_back(std::move(s));
  }
  CLRVIS_ASSIGN_OR_RETURN(node->sample_env_, Env::Create(o.env, o.model_file));
  CLRVIS_ASSIGN_OR_RETURN(node->renderer_,
                          Renderer::Create(node->sample_env_->model(), o.render.width,
                                           o.render.height, node->sample_env_->spec().camera));
  node->action_.resize(node->sample_env_->act_dim());
  CLRVIS_ASSIGN_OR_RETURN(node->participant_, dds::Participant::Create(o.dds));
  auto* p = node->participant_.get();
  CLRVIS_ASSIGN_OR_RETURN(node->weights_, dds::Reader<msg::PolicyWeights>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->requests_, dds::Reader<msg::SampleRequest>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->chunks_, dds::Writer<msg::RolloutChunk>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->frames_, dds::Writer<msg::LabelFrame>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->status_, dds::Writer<msg::NodeStatus>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->statuses_, dds::Reader<msg::NodeStatus>::Create(p));
  ActorNode* self = node.get();
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::PolicyWeights>(
      node->weights_.get(), [self](const msg::PolicyWeights& w) { self->OnWeights(w); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::SampleRequest>(
      node->requests_.get(), [self](const msg::SampleRequest& r) { self->OnRequest(r); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::NodeStatus>(
      node->statuses_.get(), [self](const msg::NodeStatus& s) { self->OnStatus(s); }));
  return node;
}

void ActorNode::OnWeights(const msg::PolicyWeights& weights) {
  if (weights.version() <= version_) {
    ++counters_.stale_weights;
    return;
  }
  auto snapshot = FromMessage(weights);
  const Env& env = *sample_env_;
  if (!snapshot.ok() || snapshot->env != options_.env || snapshot->obs_dim != env.obs_dim() ||
      snapshot->act_dim != env.act_dim() || weights.rollout_steps() > (1u << 24)) {
    ++counters_.malformed_weights;
    return;
  }
  policy_ = std::make_unique<SnapshotPolicy>(std::move(*snapshot));
  version_ = weights.version();
  for (Stream& s : streams_) {
    s.remaining = static_cast<int>(weights.rollout_steps());
    s.chunk = msg::RolloutChunk();  // rows of older weights are never sent with newer ones
  }
}

void ActorNode::OnRequest(const msg::SampleRequest& r) {
  const int64_t round = static_cast<int64_t>(r.iteration());
  // repeated or old; of the current round, a higher first id asks for more states
  if (round < last_request_ || (round == last_request_ && r.first_state_id() <= last_first_id_)) {
    return;
  }
  if (round > last_request_) {  // a new round: what is left of the last one is not wanted
    request_.reset();
    queued_.clear();
  }
  last_request_ = round;
  last_first_id_ = r.first_state_id();
  const auto& ids = r.actor_ids();
  if (!ids.empty() && std::find(ids.begin(), ids.end(), options_.actor_id) == ids.end()) {
    ++counters_.ignored_requests;  // another set of actors samples this
    return;
  }
  if (r.states_wanted() == 0 || r.states_wanted() > (1u << 24) || r.states_per_episode() == 0) {
    ++counters_.ignored_requests;
    return;
  }
  queued_.push_back(r);
  if (!request_) StartRequest();
}

void ActorNode::StartRequest() {
  if (queued_.empty()) return;
  request_ = std::make_unique<msg::SampleRequest>(std::move(queued_.front()));
  queued_.pop_front();
  const msg::SampleRequest& r = *request_;
  const auto& ids = r.actor_ids();
  const auto it = std::find(ids.begin(), ids.end(), options_.actor_id);
  const int n = ids.empty() ? 1 : static_cast<int>(ids.size());
  position_ = ids.empty() ? 0 : static_cast<int>(it - ids.begin());
  share_ = SampleShare(static_cast<int>(r.states_wanted()), n, position_);
  sampled_ = 0;
  sample_rng_.seed(r.seed() * 7919 + static_cast<uint64_t>(position_));
}

void ActorNode::OnStatus(const msg::NodeStatus& s) {
  if (s.role() == "learner" && s.health() == msg::Health::HEALTH_STOPPING) {
    learner_finished_ = true;
    loop_.Stop();
  }
}

Status ActorNode::PublishChunk(int e) {
  Stream& s = streams_[e];
  msg::RolloutChunk& c = s.chunk;
  if (c.steps() == 0) return Status::Ok();
  c.actor_id(options_.actor_id);
  c.env_index(static_cast<uint32_t>(e));
  c.episode_step(s.first_episode_step);
  c.policy_version(version_);
  c.sequence_number(sequence_++);
  c.obs_dim(static_cast<uint32_t>(s.env->obs_dim()));
  c.act_dim(static_cast<uint32_t>(s.env->act_dim()));
  CLRVIS_RETURN_IF_ERROR(chunks_->Write(c));
  ++counters_.chunks;
  c = msg::RolloutChunk();
  return Status::Ok();
}

StatusOr<bool> ActorNode::StepRollout(int budget) {
  if (!policy_ || chunks_->Matched() == 0) return false;  // no learner to send to (yet)
  bool worked = false;
  for (size_t e = 0; e < streams_.size() && budget > 0; ++e) {
    Stream& s = streams_[e];
    while (s.remaining > 0 && budget > 0) {
      Env& env = *s.env;
      msg::RolloutChunk& c = s.chunk;
      if (c.steps() == 0) s.first_episode_step = static_cast<uint32_t>(env.step_in_episode());
      const double* obs = env.obs();
      c.obs().insert(c.obs().end(), obs, obs + env.obs_dim());
      const double logp = policy_->Sample(obs, &rng_, action_.data());
      StepResult r;
      CLRVIS_RETURN_IF_ERROR(env.Step(action_.data(), &r));
      c.next_obs().insert(c.next_obs().end(), env.obs(), env.obs() + env.obs_dim());
      for (double a : action_) c.actions().push_back(static_cast<float>(a));
      c.log_probs().push_back(static_cast<float>(logp));
      c.terminated().push_back(r.terminated ? 1 : 0);
      c.truncated().push_back(r.truncated ? 1 : 0);
      c.oracle_rewards().push_back(static_cast<float>(r.oracle_reward));
      c.steps(c.steps() + 1);
      if (r.terminated || r.truncated) CLRVIS_RETURN_IF_ERROR(env.Reset());
      --s.remaining;
      --budget;
      ++counters_.steps;
      worked = true;
      if (s.remaining == 0 || static_cast<int>(c.steps()) >= options_.max_chunk_steps) {
        CLRVIS_RETURN_IF_ERROR(PublishChunk(static_cast<int>(e)));
      }
    }
  }
  return worked;
}

StatusOr<bool> ActorNode::SampleEpisode() {
  if (!request_ || !policy_ || version_ < request_->policy_version()) return false;
  // frames are volatile: a reader matched later would miss them
  if (frames_->Matched() < static_cast<int>(request_->frame_readers())) return false;
  Env& env = *sample_env_;
  const int length = env.spec().episode_length;
  CLRVIS_RETURN_IF_ERROR(env.Reset(sample_rng_()));
  // the switch step T, and the steps whose states are picked (after-step states 1..length)
  const int switch_at = request_->mixed_policy()
                            ? std::uniform_int_distribution<int>(0, length - 1)(sample_rng_)
                            : length;
  const int per_episode =
      std::min({static_cast<int>(request_->states_per_episode()), length, share_ - sampled_});
  std::vector<int> steps(length);
  for (int t = 0; t < length; ++t) steps[t] = t + 1;
  std::shuffle(steps.begin(), steps.end(), sample_rng_);
  steps.resize(per_episode);
  std::sort(steps.begin(), steps.end());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  size_t next = 0;
  Image image;
  for (int t = 1; t <= length && next < steps.size(); ++t) {
    if (t - 1 < switch_at) {
      policy_->Sample(env.obs(), &sample_rng_, action_.data());
    } else {
      for (int j = 0; j < env.act_dim(); ++j) {
        action_[j] = env.action_low()[j] +
                     unit(sample_rng_) * (env.action_high()[j] - env.action_low()[j]);
      }
    }
    StepResult r;
    CLRVIS_RETURN_IF_ERROR(env.Step(action_.data(), &r));
    if (t != steps[next]) continue;
    ++next;
    CLRVIS_RETURN_IF_ERROR(renderer_->Render(env.data(), &image));
    CLRVIS_ASSIGN_OR_RETURN(std::vector<uint8_t> png, EncodePng(image));
    msg::LabelFrame f;
    f.iteration(request_->iteration());
    f.state_id(request_->first_state_id() + (static_cast<uint64_t>(position_) << 24) +
               static_cast<uint64_t>(sampled_));
    f.actor_id(options_.actor_id);
    f.state(std::vector<float>(env.obs(), env.obs() + env.obs_dim()));
    f.width(static_cast<uint16_t>(image.width));
    f.height(static_cast<uint16_t>(image.height));
    f.image_png(std::move(png));
    f.oracle_reward(r.oracle_reward);
    CLRVIS_RETURN_IF_ERROR(frames_->Write(f));
    ++sampled_;
    ++counters_.frames;
  }
  if (sampled_ >= share_) {
    std::printf("%s: round %u: %d states sampled with policy %llu\n", options_.actor_id.c_str(),
                request_->iteration(), sampled_, static_cast<unsigned long long>(version_));
    std::fflush(stdout);
    request_.reset();
    StartRequest();
  }
  return true;
}

void ActorNode::PublishStatus() {
  msg::NodeStatus s;
  s.role("actor");
  s.node_id(options_.actor_id);
  s.iteration(last_request_ < 0 ? 0 : static_cast<uint32_t>(last_request_));
  s.health(msg::Health::HEALTH_OK);
  s.counters({dds::MakeCounter("envs", streams_.size()), dds::MakeCounter("steps", counters_.steps),
              dds::MakeCounter("chunks", counters_.chunks), dds::MakeCounter("frames", counters_.frames),
              dds::MakeCounter("stale_weights", counters_.stale_weights),
              dds::MakeCounter("malformed_weights", counters_.malformed_weights),
              dds::MakeCounter("policy_version", version_)});
  (void)status_->Write(s);  // best effort: the next one follows in a second
  last_status_ = Clock::now();
}

Status ActorNode::Run(const std::atomic<bool>* stop_flag) {
  while (!loop_.stopped() && !(stop_flag != nullptr && stop_flag->load())) {
    if (Clock::now() - last_status_ >= std::chrono::seconds(1)) PublishStatus();
    CLRVIS_ASSIGN_OR_RETURN(bool rolled, StepRollout(kStepSlice));
    bool sampled = false;
    if (!rolled) {
      CLRVIS_ASSIGN_OR_RETURN(sampled, SampleEpisode());
    }
    if (rolled || sampled) {
      loop_.Poll();
    } else {
      CLRVIS_RETURN_IF_ERROR(loop_.WaitAndPoll(std::chrono::milliseconds(200)).status());
    }
  }
  return Status::Ok();
}

}  // namespace clrvis
