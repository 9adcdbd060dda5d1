#include "learner/clrvis_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include "core/files.h"
#include "core/task_spec.h"
#include "learner/work_deal.h"

namespace clrvis {
ClrvisLoop::ClrvisLoop(const LoopOptions& options, const Clock* clock, LoopOutputs* outputs)
    : options_(options),
      clock_(clock),
      outputs_(outputs),
      roster_(options.learner.actor_timeout_s),
      rollout_ledger_(WorkDeadlines{options.learner.progress_deadline_s}) {}

StatusOr<std::unique_ptr<ClrvisLoop>> ClrvisLoop::Create(const LoopOptions& o, const Clock* clock,
                                                         LoopOutputs* outputs) {
  CLRVIS_RETURN_IF_ERROR(o.ppo.Validate("learner options"));
  CLRVIS_RETURN_IF_ERROR(o.reward_model.Validate("learner options"));
  CLRVIS_RETURN_IF_ERROR(o.learner.Validate("learner options"));
  if (o.run_dir.empty()) return InvalidArgument("the learner needs a run directory");
  if (o.actors < 1 || o.actors > 64 || o.envs < 1 || o.envs > 256) {
    return InvalidArgument("the run's layout must be 1..64 actors of 1..256 envs, not " +
                           std::to_string(o.actors) + " x " + std::to_string(o.envs));
  }
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(o.run_dir));
  CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* task, FindTask(o.env));
  std::unique_ptr<ClrvisLoop> loop(new ClrvisLoop(o, clock, outputs));
  CLRVIS_ASSIGN_OR_RETURN(loop->ppo_, PpoLearner::Create(PpoOptionsOf(o)));
  loop->pool_ = std::make_unique<ThreadPool>(o.learner.threads);
  const std::string dir = o.run_dir + "/";
  CLRVIS_ASSIGN_OR_RETURN(loop->dataset_,
                          ComparisonDataset::Open(dir + "comparisons.log", task->obs_dim));
  const bool has_checkpoint = PathExists(dir + "learner.ckpt");
  if (!o.resume && (has_checkpoint || loop->dataset_->num_states() > 0)) {
    return AlreadyExists("'" + o.run_dir + "' already holds a run: resume it or use a new one");
  }
  loop->reward_ = std::make_unique<RewardEnsemble>(task->obs_dim, o.reward_model,
                                                   loop->dataset_.get(), o.seed, loop->pool_.get());
  loop->reward_source_ = std::make_unique<RewardEnsembleSource>(loop->reward_.get());
  CLRVIS_ASSIGN_OR_RETURN(loop->session_, BeginLearnerSession(dir + "learner.session"));
  FeedbackRoundOptions fo;
  fo.config = o.learner;
  fo.seed = o.seed;
  fo.slots = o.actors * o.envs;
  fo.first_request = loop->session_.Tag(0);
  fo.resume = o.resume;
  fo.human_log = o.human_log;
  fo.person_labels = o.person_labels;
  loop->feedback_ = std::make_unique<FeedbackRound>(fo, loop->dataset_.get(), &loop->roster_,
                                                    &loop->identities_, outputs, &loop->counters_);
  LoopPosition& p = loop->position_;
  if (o.resume && has_checkpoint) {
    CLRVIS_RETURN_IF_ERROR(LoadLearnerCheckpoint(dir + "learner.ckpt", o.learner.rounds,
                                                 {loop->ppo_.get(), loop->reward_.get(), &p}));
    loop->resumed_round_ = p.round;
    std::printf("learner: resumed %s at round %d (%s), %lld env steps, %.1f human seconds\n",
                o.run_dir.c_str(), p.round, LoopPhaseName(p.phase),
                static_cast<long long>(loop->ppo_->global_step()), loop->dataset_->human_seconds());
    std::fflush(stdout);
  }
  loop->feedback_->Begin(static_cast<uint32_t>(p.round));
  // rows written after the checkpoint are written again
  CLRVIS_ASSIGN_OR_RETURN(loop->curve_,
                          CurveLog::Open(o.run_dir, static_cast<int64_t>(p.curve_rows)));
  CLRVIS_ASSIGN_OR_RETURN(loop->metrics_,
                          MetricsLog::Open(o.run_dir, static_cast<int64_t>(p.metrics_rows)));
  loop->started_s_ = loop->Now();
  return loop;
}

double ClrvisLoop::MeanRecentReturn() const {
  const std::vector<double>& r = position_.recent_returns;
  if (r.empty()) return NAN;
  return std::accumulate(r.begin(), r.end(), 0.0) / static_cast<double>(r.size());
}

// --- the loop -----------------------------------------------------------------------------------

Status ClrvisLoop::Start() {
  if (position_.reward_version > 0) {  // resumed: the embedder needs the reward model it had
    CLRVIS_RETURN_IF_ERROR(outputs_->PublishRewardModel(
        reward_->Weights(position_.reward_version, static_cast<uint32_t>(round()))));
  }
  if (position_.phase == LoopPhase::kTraining) CLRVIS_RETURN_IF_ERROR(PublishWeights(true));
  return Status::Ok();
}

Status ClrvisLoop::Republish() {
  if (position_.reward_version > 0) {
    CLRVIS_RETURN_IF_ERROR(outputs_->PublishRewardModel(
        reward_->Weights(position_.reward_version, static_cast<uint32_t>(round()))));
  }
  switch (position_.phase) {
    case LoopPhase::kTraining:
      return PublishWeights(true);
    case LoopPhase::kFeedback:
      if (!feedback_->asked()) return Status::Ok();
      CLRVIS_RETURN_IF_ERROR(PublishWeights(false));
      return feedback_->Republish(last_version_, Now());
    case LoopPhase::kDone:
      return PublishWeights(false);
  }
  return Status::Ok();
}

Status ClrvisLoop::Tick() {
  switch (position_.phase) {
    case LoopPhase::kFeedback: {
      if (feedback_->asked() && feedback_->states().AllComplete()) feedback_->NoteComplete(Now());
      CLRVIS_ASSIGN_OR_RETURN(bool have_feedback, feedback_->TakeFeedback());
      if (have_feedback) {
        CLRVIS_RETURN_IF_ERROR(FitAndPublish());
        position_.phase = LoopPhase::kTraining;
        position_.steps_in_phase = 0;
        CLRVIS_RETURN_IF_ERROR(Checkpoint());
        // the fit took seconds: the statuses of the actors that came meanwhile are taken before
        // the next tick splits the rollout among the live ones
        publish_pending_ = true;
        return Status::Ok();
      }
      if (!feedback_->asked()) return StartRound();
      if (!reader_restarted_.empty()) {
        const std::string who = reader_restarted_;
        reader_restarted_.clear();
        return feedback_->AskAgainWhole(Now(), "the " + who + " made a new participant");
      }
      return feedback_->Redeal(Now());
    }
    case LoopPhase::kTraining:
      if (publish_pending_) {
        publish_pending_ = false;
        return PublishWeights(true);
      }
      if (ppo_->ready()) return Train();
      if (RolloutStalled()) {
        ++counters_.republished;  // deal what is missing anew
        return PublishWeights(true);
      }
      return Status::Ok();
    case LoopPhase::kDone:
      return Status::Ok();
  }
  return Status::Ok();
}

Status ClrvisLoop::Stop() { return done() ? Status::Ok() : Checkpoint(); }

StatusOr<bool> ClrvisLoop::ActorsArrived() {
  if (!actors_arrived_) {
    CLRVIS_ASSIGN_OR_RETURN(actors_arrived_,
                            roster_.AllHere(options_.actors, Now(), Now() - started_s_,
                                            options_.learner.actors_wait_s));
    if (actors_arrived_) actors_met_s_ = Now() - started_s_;
  }
  return actors_arrived_;
}

Status ClrvisLoop::StartRound() {
  CLRVIS_ASSIGN_OR_RETURN(bool arrived, ActorsArrived());
  if (!arrived) return Status::Ok();
  const std::vector<std::string> actors = roster_.Dealable(Now());
  if (actors.empty()) return Status::Ok();        // wait for an actor
  CLRVIS_RETURN_IF_ERROR(PublishWeights(false));  // the policy the states are sampled with
  return feedback_->Ask(actors, last_version_, position_.reward_version, Now());
}

Status ClrvisLoop::PublishWeights(bool with_rollout) {
  const bool fresh = ppo_->update() != published_update_;  // new parameters
  RolloutOrder order;
  order.seed = options_.seed;
  if (with_rollout) {
    // what is missing of the rollout, slot by slot, dealt by learner/work_deal.h: a fresh
    // rollout to the actors in id order; after a stall a slot stays with a holder that keeps
    // up and goes from any other to another actor
    // new parameters: the holders of the last rollout hold nothing of this one, even when
    // there is no one to deal it to (its slots, dealt to no one, stall once an actor is live;
    // kept, they named a finished holder that a restart with its id made live again)
    if (fresh) rollout_ledger_.Clear();
    const std::vector<std::string> actors = roster_.Dealable(Now());
    if (actors.empty()) return Status::Ok();  // no actor yet: dealt once one is live
    const std::vector<PpoLearner::Missing> missing = ppo_->MissingSteps();
    std::vector<uint32_t> slots;
    for (const PpoLearner::Missing& m : missing) slots.push_back(m.slot);
    const std::vector<std::string> to = DealUnits(slots, actors, rollout_ledger_, roster_, Now());
    for (size_t i = 0; i < missing.size(); ++i) {
      order.work.push_back(
          {missing[i].slot, to[i], static_cast<uint32_t>(missing[i].steps), missing[i].from});
      rollout_ledger_.Deal(missing[i].slot, to[i], Now());
    }
    const size_t dealt = order.work.size();
    for (const auto& [k, actor] : ProbationCopies(dealt, roster_.OnProbation(Now()))) {
      SlotWork copy = order.work[k];
      copy.actor_id = actor;
      order.work.push_back(copy);
    }
  }
  last_version_ = session_.Tag(++publications_);
  const PolicySnapshot policy = ppo_->Policy(last_version_);
  if (fresh) {
    accept_from_version_ = last_version_;  // new parameters: older chunks are stale
    published_update_ = ppo_->update();
    rollout_started_s_ = Now();
  }
  return outputs_->PublishPolicy(policy, order);
}

bool ClrvisLoop::RolloutStalled() {
  // looked at twice a second: a deadline is seconds
  if (Now() - last_stall_check_s_ < 0.5) return false;
  last_stall_check_s_ = Now();
  if (roster_.Dealable(Now()).empty()) return false;  // no one to deal to
  bool stalled = false;
  for (const std::string& actor : rollout_ledger_.Overdue(Now())) {
    std::printf(
        "learner: round %d: %s delivered nothing of its rollout slots for %.1f s (its deadline "
        "%.1f s): suspect until it delivers; its slots go to another actor\n",
        round(), actor.c_str(), rollout_ledger_.IdleOf(actor, Now()),
        rollout_ledger_.DeadlineOf(actor));
    roster_.Suspect(actor, Now());
    ++counters_.overdue_actors;
    stalled = true;
  }
  for (const PpoLearner::Missing& m : ppo_->MissingSteps()) {
    const std::string& holder = rollout_ledger_.HolderOf(m.slot);
    if (holder.empty() || !roster_.IsLive(holder, Now())) stalled = true;
  }
  if (stalled) std::fflush(stdout);
  return stalled;
}

Status ClrvisLoop::FitAndPublish() {
  const double start = Now();
  // before the fit: the last round's model on states it has not seen (after the first round)
  position_.heldout_agreement =
      reward_->fitted_once() ? feedback_->Agreement(reward_.get()) : RewardAgreement{};
  CLRVIS_ASSIGN_OR_RETURN(FitStats fit, reward_->Fit());
  CLRVIS_RETURN_IF_ERROR(outputs_->PublishRewardModel(
      reward_->Weights(++position_.reward_version, static_cast<uint32_t>(round()))));
  ++counters_.reward_fits;
  position_.fit_agreement = feedback_->Agreement(reward_.get());
  std::printf(
      "learner: round %d: reward model fitted (%d steps, loss %.4f -> %.4f, %.3g implied "
      "comparisons, %.1f s); orders %.3f of the round's state pairs as the oracle does "
      "(%.3f in the top quarter; %.3f and %.3f before the fit); human seconds so far %.1f\n",
      round(), fit.steps, fit.first_loss, fit.last_loss, fit.implied_comparisons, Now() - start,
      position_.fit_agreement.all, position_.fit_agreement.top_quarter,
      position_.heldout_agreement.all, position_.heldout_agreement.top_quarter,
      dataset_->human_seconds());
  std::fflush(stdout);
  return Status::Ok();
}

Status ClrvisLoop::Train() {
  UpdateLog log;
  const double start = Now();
  CLRVIS_RETURN_IF_ERROR(ppo_->Update(reward_source_.get(), &log));
  log.collect_seconds = start - rollout_started_s_;
  log.update_seconds = Now() - start;
  position_.steps_in_phase += ppo_->batch();
  std::vector<double>& recent = position_.recent_returns;
  for (const EpisodeRecord& e : log.episodes) {
    recent.push_back(e.oracle_return);
    if (recent.size() > static_cast<size_t>(options_.learner.eval_episodes)) {
      recent.erase(recent.begin());
    }
  }
  CLRVIS_RETURN_IF_ERROR(curve_->Append(log, round(), WallSeconds()));
  if (ppo_->done() || position_.steps_in_phase >= options_.learner.feedback_interval) {
    return EndRound();
  }
  if (ppo_->update() % options_.learner.checkpoint_every_updates == 0) {
    CLRVIS_RETURN_IF_ERROR(Checkpoint());
  }
  return PublishWeights(true);
}

Status ClrvisLoop::EndRound() {
  const double mean = MeanRecentReturn();
  MetricsRow row;
  row.round = round();
  row.human_seconds = dataset_->human_seconds();
  row.env_steps = ppo_->global_step();
  row.oracle_return = mean;
  row.episodes = position_.recent_returns.size();
  row.wall_s = WallSeconds();
  row.rankings = dataset_->rankings().size();
  row.comparison_sets = dataset_->comparison_sets().size();
  row.states = dataset_->num_states();
  row.agreement = position_.fit_agreement.all;
  row.agreement_top = position_.fit_agreement.top_quarter;
  row.heldout_agreement = position_.heldout_agreement.all;
  row.heldout_agreement_top = position_.heldout_agreement.top_quarter;
  CLRVIS_RETURN_IF_ERROR(metrics_->Append(row));
  std::printf(
      "learner: round %d done: %lld env steps, %.1f human seconds, oracle return %.3f (mean of "
      "the last %zu episodes), %.0f s\n",
      round(), static_cast<long long>(row.env_steps), row.human_seconds, mean, row.episodes,
      row.wall_s);
  std::fflush(stdout);
  feedback_->End();
  if (round() + 1 < options_.learner.rounds && !ppo_->done()) {
    ++position_.round;
    position_.phase = LoopPhase::kFeedback;
    position_.steps_in_phase = 0;
    feedback_->Begin(static_cast<uint32_t>(round()));
  } else {
    position_.phase = LoopPhase::kDone;
  }
  CLRVIS_RETURN_IF_ERROR(Checkpoint());
  if (done()) {
    CLRVIS_RETURN_IF_ERROR(PublishWeights(false));  // the final policy, actors hold still
    std::printf("learner: run finished after %d rounds, %lld env steps, %.1f human seconds\n",
                round() + 1, static_cast<long long>(ppo_->global_step()),
                dataset_->human_seconds());
    std::fflush(stdout);
  }
  return Status::Ok();
}

Status ClrvisLoop::Checkpoint() {
  // the rows the checkpoint counts are on disk before it is
  CLRVIS_RETURN_IF_ERROR(curve_->Sync());
  CLRVIS_RETURN_IF_ERROR(metrics_->Sync());
  LoopPosition at = position_;
  at.curve_rows = static_cast<uint64_t>(curve_->rows());
  at.metrics_rows = static_cast<uint64_t>(metrics_->rows());
  CLRVIS_RETURN_IF_ERROR(
      SaveLearnerCheckpoint(options_.run_dir + "/learner.ckpt", {ppo_.get(), reward_.get(), &at}));
  return RecordLearnerWall(options_.run_dir + "/learner.session", session_, WallSeconds());
}

}  // namespace clrvis
