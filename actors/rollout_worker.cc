#include "actors/rollout_worker.h"

namespace clrvis {

StatusOr<std::unique_ptr<RolloutWorker>> RolloutWorker::Create(const RolloutWorkerOptions& o) {
  if (o.envs < 1 || o.envs > 256) {
    return InvalidArgument("actor envs must be 1..256, not " + std::to_string(o.envs));
  }
  if (o.max_chunk_steps < 1) return InvalidArgument("max_chunk_steps must be >= 1");
  std::unique_ptr<RolloutWorker> w(new RolloutWorker(o));
  for (int e = 0; e < o.envs; ++e) {
    Stream s;
    CLRVIS_ASSIGN_OR_RETURN(s.env, Env::Create(o.env, o.model_file));
    CLRVIS_RETURN_IF_ERROR(s.env->Reset(o.seed * 1000 + static_cast<uint64_t>(e)));
    s.chunk.Reserve(o.max_chunk_steps, s.env->obs_dim(), s.env->act_dim());
    s.chunk.actor_id = o.actor_id;
    s.chunk.env_index = static_cast<uint32_t>(e);
    w->streams_.push_back(std::move(s));
  }
  w->action_.resize(w->streams_[0].env->act_dim());
  w->obs_.resize(w->streams_[0].env->obs_dim());
  return w;
}

void RolloutWorker::SetRollout(uint64_t version, int steps) {
  version_ = version;
  for (Stream& s : streams_) {
    s.remaining = steps;
    s.chunk.Clear();  // rows of older weights are never sent with newer ones
  }
}

bool RolloutWorker::has_work() const {
  for (const Stream& s : streams_) {
    if (s.remaining > 0) return true;
  }
  return false;
}

Status RolloutWorker::Send(int env_index, const ChunkSink& sink) {
  RolloutChunk& c = streams_[env_index].chunk;
  if (c.steps == 0) return Status::Ok();
  c.policy_version = version_;
  c.sequence_number = sequence_++;
  CLRVIS_RETURN_IF_ERROR(sink(c));
  c.Clear();
  return Status::Ok();
}

StatusOr<int> RolloutWorker::Step(SnapshotPolicy* policy, int budget, const ChunkSink& sink) {
  int taken = 0;
  for (size_t e = 0; e < streams_.size() && taken < budget; ++e) {
    Stream& s = streams_[e];
    Env& env = *s.env;
    while (s.remaining > 0 && taken < budget) {
      RolloutChunk& c = s.chunk;
      if (c.steps == 0) c.episode_step = static_cast<uint32_t>(env.step_in_episode());
      std::copy(env.obs(), env.obs() + env.obs_dim(), obs_.begin());
      const double logp = policy->Sample(obs_.data(), &rng_, action_.data());
      StepResult r;
      CLRVIS_RETURN_IF_ERROR(env.Step(action_.data(), &r));
      c.Append(obs_.data(), env.obs(), action_.data(), logp, r.terminated, r.truncated,
               r.oracle_reward);
      if (r.terminated || r.truncated) CLRVIS_RETURN_IF_ERROR(env.Reset());
      --s.remaining;
      ++taken;
      ++steps_;
      if (s.remaining == 0 || c.steps >= options_.max_chunk_steps) {
        CLRVIS_RETURN_IF_ERROR(Send(static_cast<int>(e), sink));
      }
    }
  }
  return taken;
}

}  // namespace clrvis
