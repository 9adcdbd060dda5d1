#include "actors/rollout_worker.h"

namespace clrvis {

StatusOr<std::unique_ptr<RolloutWorker>> RolloutWorker::Create(const RolloutWorkerOptions& o) {
  if (o.max_chunk_steps < 1) return InvalidArgument("max_chunk_steps must be >= 1");
  CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* task, FindTask(o.env));
  std::unique_ptr<RolloutWorker> w(new RolloutWorker(o));
  w->chunk_.Reserve(o.max_chunk_steps, task->obs_dim, task->act_dim);
  w->chunk_.actor_id = o.actor_id;
  w->action_.resize(static_cast<size_t>(task->act_dim));
  w->obs_.resize(static_cast<size_t>(task->obs_dim));
  return w;
}

StatusOr<Env*> RolloutWorker::EnvOf(uint32_t slot) {
  auto it = envs_.find(slot);
  if (it == envs_.end()) {
    CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<Env> env,
                            Env::Create(options_.env, options_.model_file));
    it = envs_.emplace(slot, std::move(env)).first;
  }
  return it->second.get();
}

Status RolloutWorker::SetWork(uint64_t version, uint64_t seed, const std::vector<SlotWork>& work) {
  // the older work is not wanted whatever comes of the newer (and its environments may be
  // restored to other states below)
  work_.clear();
  current_ = 0;
  chunk_.Clear();
  std::vector<Job> jobs;
  for (const SlotWork& w : work) {
    if (w.actor_id != options_.actor_id || w.steps == 0) continue;
    if (w.slot >= kMaxSlots || w.steps > kMaxSlotSteps) {
      return InvalidArgument("work of slot " + std::to_string(w.slot) + " for " +
                             std::to_string(w.steps) + " steps is past a run's bounds");
    }
    CLRVIS_ASSIGN_OR_RETURN(Env * env, EnvOf(w.slot));
    Job job;
    job.slot = w.slot;
    job.remaining = static_cast<int>(w.steps);
    job.state = w.start;
    job.state.slot = w.slot;
    job.rng = StreamRng(SeedOf(seed, "actions", {w.slot}), w.start.rng_position);
    // the slot's state, from the learner: what this actor did before does not count
    if (!w.start.started) {
      CLRVIS_RETURN_IF_ERROR(env->Reset(SeedOf(seed, "reset", {w.slot, 0})));
      job.state.started = true;
      job.state.episode = 0;
      job.state.episode_step = 0;
    } else {
      CLRVIS_RETURN_IF_ERROR(
          env->SetPhysics(w.start.physics, static_cast<int>(w.start.episode_step)));
    }
    jobs.push_back(std::move(job));
  }
  version_ = version;
  seed_ = seed;
  work_ = std::move(jobs);
  return Status::Ok();
}

bool RolloutWorker::has_work() const {
  for (size_t k = current_; k < work_.size(); ++k) {
    if (work_[k].remaining > 0) return true;
  }
  return false;
}

Status RolloutWorker::Send(const ChunkSink& sink) {
  if (chunk_.steps == 0) return Status::Ok();
  Job& job = work_[current_];
  chunk_.policy_version = version_;
  chunk_.sequence_number = sequence_++;
  chunk_.end.slot = job.slot;
  chunk_.end.steps = job.state.steps;
  chunk_.end.episode = job.state.episode;
  chunk_.end.episode_step = job.state.episode_step;
  chunk_.end.started = true;
  chunk_.end.rng_position = job.rng.position();
  envs_.at(job.slot)->PhysicsInto(&chunk_.end.physics);
  CLRVIS_RETURN_IF_ERROR(sink(chunk_));
  chunk_.Clear();
  return Status::Ok();
}

StatusOr<int> RolloutWorker::Step(SnapshotPolicy* policy, int budget, const ChunkSink& sink) {
  int taken = 0;
  while (current_ < work_.size() && taken < budget) {
    Job& job = work_[current_];
    if (job.remaining == 0) {
      ++current_;
      continue;
    }
    Env& env = *envs_.at(job.slot);
    if (chunk_.steps == 0) {
      chunk_.slot = job.slot;
      chunk_.first_step = job.state.steps;
      chunk_.episode_step = job.state.episode_step;
    }
    std::copy(env.obs(), env.obs() + env.obs_dim(), obs_.begin());
    const double logp = policy->Sample(obs_.data(), &job.rng, action_.data());
    StepResult r;
    CLRVIS_RETURN_IF_ERROR(env.Step(action_.data(), &r));
    chunk_.Append(obs_.data(), env.obs(), action_.data(), logp, r.terminated, r.truncated,
                  r.oracle_reward);
    ++job.state.steps;
    ++job.state.episode_step;
    if (r.terminated || r.truncated) {  // the slot's next episode, with its own seed
      ++job.state.episode;
      job.state.episode_step = 0;
      CLRVIS_RETURN_IF_ERROR(env.Reset(SeedOf(seed_, "reset", {job.slot, job.state.episode})));
    }
    --job.remaining;
    ++taken;
    ++steps_;
    if (job.remaining == 0 || chunk_.steps >= options_.max_chunk_steps) {
      CLRVIS_RETURN_IF_ERROR(Send(sink));
    }
  }
  return taken;
}

}  // namespace clrvis
