#include "actors/actor_loop.h"

#include <csignal>
#include <cstdio>

namespace clrvis {
namespace {

// the slice of env steps between two looks at the inputs: short enough that new weights,
// requests and a stop are seen within a few milliseconds
constexpr int kStepSlice = 256;

}  // namespace

StatusOr<std::unique_ptr<ActorLoop>> ActorLoop::Create(const ActorLoopOptions& o,
                                                       const Clock* clock) {
  if (o.envs < 1 || o.envs > 256) {
    return InvalidArgument("actor envs must be 1..256, not " + std::to_string(o.envs));
  }
  std::unique_ptr<ActorLoop> loop(new ActorLoop(o, clock));
  CLRVIS_ASSIGN_OR_RETURN(loop->worker_, RolloutWorker::Create(o.rollout));
  CLRVIS_ASSIGN_OR_RETURN(loop->sampler_, StateSampler::Create(o.rollout.env, o.rollout.model_file,
                                                               o.render, o.rollout.actor_id));
  return loop;
}

void ActorLoop::OnWeights(uint64_t version, StatusOr<PolicySnapshot> policy,
                          const RolloutOrder& rollout) {
  if (version <= version_) {
    ++counters_.stale_weights;
    return;
  }
  const Env& env = sampler_->env();
  bool plausible = rollout.work.size() <= 65536;
  for (const SlotWork& w : rollout.work) plausible = plausible && w.steps <= (1u << 24);
  if (!policy.ok() || policy->env != options_.rollout.env || policy->obs_dim != env.obs_dim() ||
      policy->act_dim != env.act_dim() || !plausible) {
    ++counters_.malformed_weights;
    return;
  }
  if (Status s = worker_->SetWork(version, rollout.seed, rollout.work); !s.ok()) {
    ++counters_.malformed_weights;  // a slot state that does not fit the environment
    std::fprintf(stderr, "%s: refused the weights' rollout: %s\n",
                 options_.rollout.actor_id.c_str(), s.ToString().c_str());
    return;
  }
  policy_ = std::make_unique<SnapshotPolicy>(std::move(*policy));
  version_ = version;
}

void ActorLoop::OnRequest(const SampleRequest& request) {
  const StateSampler::Offered offered = sampler_->Offer(request);
  if (offered == StateSampler::Offered::kNotOurs || offered == StateSampler::Offered::kInvalid) {
    ++counters_.ignored_requests;
  }
}

void ActorLoop::OnLearnerStatus(const NodeReport& learner) {
  if (learner.health == Health::kStopping) {
    learner_finished_ = true;
    return;
  }
  suspect_ = learner.Counter(kSuspectCounterPrefix + options_.rollout.actor_id).has_value();
  if (suspect_) ++suspected_;
}

void ActorLoop::SayWhyWaiting(const SampleRequest& request, const FrameReach& reach, int matched,
                              const ActorOutputs& outputs) {
  const double now = clock_->Seconds();
  if (!waiting_since_s_) waiting_since_s_ = now;
  if (now - *waiting_since_s_ < 10 || (last_said_s_ && now - *last_said_s_ < 10)) return;
  last_said_s_ = now;
  const std::string roles = outputs.FrameReaderRoles();
  std::fprintf(stderr,
               "%s: round %u's states wait for policy %llu (have %llu) and readers of %u of the "
               "run's frame-reading roles (%d matched; readers: %s; %d matched in all)\n",
               options_.rollout.actor_id.c_str(), request.round,
               static_cast<unsigned long long>(request.policy_version),
               static_cast<unsigned long long>(version_), request.frame_readers, matched,
               roles.empty() ? "none" : roles.c_str(), reach.frame_readers);
}

StatusOr<bool> ActorLoop::Work(ActorOutputs* outputs) {
  using Fault = ActorLoopOptions::Fault;
  if (!policy_ || options_.fault == Fault::kNeverDeliver) return false;
  if (worker_->has_work() && outputs->LearnerReads()) {
    CLRVIS_ASSIGN_OR_RETURN(
        int steps, worker_->Step(policy_.get(), kStepSlice, [outputs](const RolloutChunk& c) {
          return outputs->SendChunk(c);
        }));
    if (steps > 0) return true;
  }
  const SampleRequest* request = sampler_->current();
  if (request == nullptr) return false;
  const FrameReach reach = outputs->Frames();
  // frame_readers beyond the run's roles asks for a recorder of the run as well
  // (tests/data/make_captures.sh, bench/record_rounds.sh: a capture that misses no frame)
  int matched = reach.frame_roles;
  if (static_cast<int>(request->frame_readers) > reach.run_frame_roles) matched += reach.recorder;
  if (version_ < request->policy_version || matched < static_cast<int>(request->frame_readers)) {
    SayWhyWaiting(*request, reach, matched, *outputs);
    return false;
  }
  waiting_since_s_.reset();
  CLRVIS_ASSIGN_OR_RETURN(bool sampled,
                          sampler_->SampleEpisode(policy_.get(), [outputs](const LabelFrame& f) {
                            return outputs->SendFrame(f);
                          }));
  if (sampled && options_.fault == Fault::kDieMidSample) {
    std::fprintf(stderr, "%s: fault die-mid-sample: killing itself after %llu frames\n",
                 options_.rollout.actor_id.c_str(),
                 static_cast<unsigned long long>(sampler_->frames()));
    std::raise(SIGKILL);
  }
  return sampled;
}

NodeReport ActorLoop::Report() const {
  NodeReport r;
  r.role = "actor";
  r.node_id = options_.rollout.actor_id;
  r.round = sampler_->last_round() < 0 ? 0 : static_cast<uint32_t>(sampler_->last_round());
  r.health = Health::kOk;
  if (options_.fault == ActorLoopOptions::Fault::kNeverDeliver) {
    r.detail = "fault never-deliver: takes its slots, sends nothing of them";
  }
  if (suspect_) {
    r.health = Health::kDegraded;
    r.detail =
        "the learner holds this actor suspect: it held work past its progress deadline, "
        "which went to another actor" +
        (r.detail.empty() ? "" : "; " + r.detail);
  }
  r.Add("suspected", suspected_);
  r.Add("envs", static_cast<uint64_t>(options_.envs));
  r.Add("steps", worker_->steps());
  r.Add("chunks", worker_->chunks());
  r.Add("frames", sampler_->frames());
  r.Add("stale_weights", counters_.stale_weights);
  r.Add("malformed_weights", counters_.malformed_weights);
  r.Add("ignored_requests", counters_.ignored_requests);
  r.Add("policy_version", version_);
  r.Add("learner_finished", learner_finished_ ? 1 : 0);
  return r;
}

}  // namespace clrvis
