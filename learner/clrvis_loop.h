// ClrvisLoop: the paper's Algorithm 1 as the learner runs it, without DDS. For each round
// i = 0 .. rounds-1:
//
//   feedback  ask the live actors for states_per_round states of the current policy (one
//             SampleRequest: the round's sample slots dealt to the actors; the slots of an
//             actor that goes quiet are handed to the live ones by another request of the
//             round), keep the round's frames, wait for all of them and the round's feedback (a
//             ClusterRanking, or DRLHP Comparisons), store both in the comparison dataset (its
//             fsync is the acknowledgement), fit the reward model (initial_steps the first time,
//             steps_per_round after; or epochs, reward_model.schedule) and publish it;
//   training  PPO on the learned reward for feedback_interval env steps: publish the policy
//             with the rollout order (which actor steps which rollout slot how far, from which
//             state: core/rollout_slot.h), take the chunks of exactly those parameters, update,
//             publish again; a rollout that stalls goes out again under a new version, the
//             slots of an actor that died or sat on them past its progress deadline dealt to
//             another live actor (learner/work_ledger.h: liveness by progress; such an actor
//             is suspect, and the learner DEGRADED, until it delivers again).
//
// Repeatable: what the loop computes depends on the run's config and seed alone, never on
// which actor took which slot, how many there were, or the order inputs came in (slots and
// state ids fix every row's place; learner/ppo_learner.h, learner/round_states.h). A
// session's first round waits for the run's `actors` actors (an error names how many are
// missing after learner.actors_wait_s).
//
// The oracle reward never reaches training: the frames' and chunks' oracle rewards feed only
// the logs (metrics.csv, curve.csv: learner/run_logs.h). Inputs are plain values that the node
// converts from DDS; a malformed, stale or repeated input is counted and dropped, never
// applied (malformed is judged first, from the input alone, so a sample that is both counts as
// malformed whenever it comes; stale is well-formed but for a round or policy gone by). Time comes
// from the injected Clock, outputs go through LoopOutputs, and everything happens on the thread
// that calls the loop.
//
// Durability: every round's states and feedback are in RUN/comparisons.log before they are
// used; RUN/learner.ckpt (learner/learner_checkpoint.h, at every round and every
// checkpoint_every_updates) holds the rest. Resumed, the loop continues from the checkpoint with
// all acknowledged feedback, and ends as a run that never stopped would; a ranking a person
// gave that the learner had not acknowledged is taken from the human labeler's log
// (core/ranking_log.h). RUN/learner.session numbers the sessions (learner/learner_session.h).
//
// Its parts: clrvis_loop.cc (made from a run folder, and the steps of the loop),
// clrvis_loop_inputs.cc (how each sample from outside is judged), clrvis_loop_report.cc (what
// its status says).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "core/actor_identities.h"
#include "core/clock.h"
#include "core/feedback.h"
#include "core/nn/policy_snapshot.h"
#include "core/nn/reward_net.h"
#include "core/node_report.h"
#include "core/rollout_chunk.h"
#include "core/sampling.h"
#include "core/thread_pool.h"
#include "learner/actor_roster.h"
#include "learner/comparison_dataset.h"
#include "learner/feedback_round.h"
#include "learner/learner_checkpoint.h"
#include "learner/learner_config.h"
#include "learner/learner_counters.h"
#include "learner/learner_session.h"
#include "learner/loop_outputs.h"
#include "learner/ppo_learner.h"
#include "learner/reward_ensemble.h"
#include "learner/reward_learning.h"
#include "learner/reward_model.h"
#include "learner/run_logs.h"
#include "learner/work_ledger.h"

namespace clrvis {

struct LoopOptions {
  std::string env = "reacher";
  uint64_t seed = 0;
  PpoConfig ppo;
  RewardModelConfig reward_model;
  LearnerConfig learner;
  std::string run_dir;         // comparisons.log, learner.ckpt, metrics.csv, curve.csv
  bool resume = false;         // continue from run_dir's checkpoint
  std::string human_log;       // the human labeler's ranking log, read on resume (may not exist)
  bool person_labels = false;  // labeler.kind human: no feedback deadline (learner_config.h)
  // the run's layout (actors.count, actors.envs): actors * envs rollout slots, as many sample
  // slots per round; a session's first round waits for `actors` live actors
  int actors = 1;
  int envs = 1;
};

// The PPO learner a loop with these options trains (its env, seed, schedule and rollout slots).
inline PpoLearnerOptions PpoOptionsOf(const LoopOptions& o) {
  PpoLearnerOptions po;
  po.env = o.env;
  po.seed = o.seed;
  po.ppo = o.ppo;
  po.total_steps = o.learner.total_steps();
  po.slots = o.actors * o.envs;
  return po;
}

class ClrvisLoop {
 public:
  // Opens (or, resuming, restores) the run in options.run_dir. `clock` and `outputs` outlive it.
  static StatusOr<std::unique_ptr<ClrvisLoop>> Create(const LoopOptions& options,
                                                      const Clock* clock, LoopOutputs* outputs);

  // Once, before the first Tick: a resumed loop publishes again what the others need (the
  // reward model; in training, the policy and its rollout).
  Status Start();
  // The node's participant is new (its discovery stalled): publishes again what the others
  // need of the loop now — the reward model, the policy (with its rollout in training) and, in
  // a round that asked, the round's request for the states still missing.
  Status Republish();
  // Advances the loop as far as its inputs allow: may start a round, fit, train, publish and
  // checkpoint. Call it often (every few tens of milliseconds) and after taking new inputs.
  Status Tick();
  // Stopped before the end: keeps the place (checkpoint).
  Status Stop();

  // `identity`: the certificate of the sample's writer under DDS Security (Participant::
  // WriterOf), "" without it; an actor id is its first announcer's (core/actor_identities.h).
  void OnChunk(const RolloutChunk& chunk, const std::string& identity = "");
  void OnFrame(const LabelFrame& frame, const std::string& identity = "");
  void OnRanking(const ClusterRanking& ranking);
  void OnComparisons(const ComparisonSet& comparisons);
  // An actor's status, written under `identity`: it is live (if the id is that identity's).
  void OnActorStatus(const std::string& actor_id, const std::string& identity = "");
  // Another node's status (its `discovery_restarts` counter): a frame reader (an embedder, a
  // labeler) that made a new participant since it was last heard may have missed the frames of
  // the round asked: the round is asked again whole at the next Tick, not at its deadline. At
  // most 64 frame readers are kept (their ids come from the network).
  void OnNodeStatus(const NodeReport& report);

  bool done() const { return position_.phase == LoopPhase::kDone; }
  int round() const { return position_.round; }
  LoopPhase phase() const { return position_.phase; }
  // whether this session continued a run from its checkpoint, and at which round
  bool resumed() const { return resumed_round_ >= 0; }
  int resumed_round() const { return resumed_round_; }
  const LearnerCounters& counters() const { return counters_; }
  // What NodeStatus says of the learner: round, phase, health (stopping when done), counters.
  NodeReport Report() const;
  const PpoLearner& ppo() const { return *ppo_; }
  const RewardModel& reward_model() const { return reward_->member(0); }
  const RewardEnsemble& reward_ensemble() const { return *reward_; }
  const ComparisonDataset& dataset() const { return *dataset_; }

 private:
  ClrvisLoop(const LoopOptions& options, const Clock* clock, LoopOutputs* outputs);
  double Now() const { return clock_->Seconds(); }
  double WallSeconds() const { return session_.wall_before_s + (Now() - started_s_); }
  double MeanRecentReturn() const;  // of the last eval_episodes episodes; NaN before any

  // feedback phase (the rest is FeedbackRound's)
  // Whether feedback (`what`: "a ranking", "comparisons") of `round` that validated as `valid`
  // is for the round waiting for it; if not, counted (malformed or stale) and dropped.
  bool TakesFeedback(const Status& valid, uint32_t round, const char* what);
  Status StartRound();
  // whether the run's actors are all here (once per session); an error after actors_wait_s
  StatusOr<bool> ActorsArrived();
  Status FitAndPublish();
  // training phase
  Status PublishWeights(bool with_rollout);
  // whether the rollout must be dealt again: a slot nobody holds while an actor is live, or
  // whose holder is not live or sat on it past its deadline (held suspect from now)
  bool RolloutStalled();
  // what the rollout waits for, slot by slot (its holder, how long it has been idle)
  std::string RolloutWaiting() const;
  Status Train();
  Status EndRound();
  Status Checkpoint();

  LoopOptions options_;
  const Clock* clock_;
  LoopOutputs* outputs_;
  std::unique_ptr<PpoLearner> ppo_;
  std::unique_ptr<ThreadPool> pool_;  // the reward fit's; asleep during PPO
  std::unique_ptr<ComparisonDataset> dataset_;
  std::unique_ptr<RewardEnsemble> reward_;
  std::unique_ptr<RewardEnsembleSource> reward_source_;
  std::unique_ptr<CurveLog> curve_;
  std::unique_ptr<MetricsLog> metrics_;

  LoopPosition position_;  // checkpointed

  // this session's
  LearnerSession session_;
  int resumed_round_ = -1;
  double started_s_ = 0;
  bool actors_arrived_ = false;
  double actors_met_s_ = -1;  // seconds from the session's start until its actors were all live
  std::map<std::string, uint64_t> reader_restarts_;  // each frame reader's discovery_restarts
  std::string reader_restarted_;  // a frame reader that made a new participant ("" if none)
  uint64_t publications_ = 0;     // policies published; the last one's version:
  uint64_t last_version_ = 0;
  uint64_t accept_from_version_ = 0;  // chunks of versions >= this are of the current params
  int64_t published_update_ = -1;     // the PPO update whose parameters were last published
  double rollout_started_s_ = 0;      // when those parameters were first published
  double last_stall_check_s_ = -1e300;
  bool publish_pending_ = false;  // the fit is done: publish the policy on the next tick
  ActorRoster roster_;
  ActorIdentities identities_;
  WorkLedger rollout_ledger_;  // who holds which rollout slot of the current parameters
  LearnerCounters counters_;
  std::unique_ptr<FeedbackRound> feedback_;
};

}  // namespace clrvis
