// LearnerNode: the learner process, owner of the paper's Algorithm 1. For each round
// i = 0 .. rounds-1: ask the actors for states of the current policy (SampleRequest i), wait
// for the round's feedback (a ClusterRanking, or DRLHP Comparisons), add it to the comparison
// dataset (fsync'd: the acknowledgement), fit the reward model (initial_steps the first time,
// steps_per_iteration after), broadcast RewardModelWeights, then run PPO on the learned reward
// for feedback_interval env steps, and go on.
//
// PPO is on-policy: each update trains on one rollout gathered from chunks of the weights it
// last published (learner/ppo_learner.h). A chunk of older weights is stale and dropped (and
// counted); so is one from the future or of the wrong shape (malformed). The rollout is split
// between the actors alive (heard within actor_timeout_s): PolicyWeights.rollout_steps tells
// each how many steps per environment to send; if the rollout stalls (an actor died) the same
// parameters go out again under a new version with a new split.
//
// A round's states are split the same way (SampleRequest.actor_ids). An actor that goes quiet
// (not heard within actor_timeout_s) before sending its share is lost: the states it still
// owed are asked of the live actors by another request of the same round with a higher
// first_state_id, so the round's map need not wait for the embedder's round timeout.
//
// The oracle reward never reaches training: LabelFrame.oracle_reward is not read, and the
// chunks' oracle rewards only feed the log (metrics.csv: per round, human seconds so far, the
// mean oracle return of the latest episodes, env steps, wall time; curve.csv: per update).
//
// Durability: every round's states and feedback are in RUN/comparisons.log before they are
// used; RUN/learner.ckpt (written at every round and every checkpoint_every_updates) holds
// PPO, the reward model and the loop's position. Resumed, the node continues from the
// checkpoint with all acknowledged feedback; a ranking a person gave that the learner had not
// acknowledged is taken from the human labeler's log (HumanLabelerConfig.log_file).
// All work happens on the thread that calls Run().
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

#include "core/dds/endpoint.h"
#include "core/dds/take_loop.h"
#include "core/feedback.h"
#include "learner/comparison_dataset.h"
#include "learner/learner_config.h"
#include "learner/ppo_learner.h"
#include "learner/reward_learning.h"
#include "learner/reward_model.h"

namespace clrvis {

struct LearnerNodeOptions {
  std::string env = "reacher";
  uint64_t seed = 0;
  PpoConfig ppo;
  RewardModelConfig reward_model;
  LearnerConfig learner;
  std::string run_dir;    // comparisons.log, learner.ckpt, metrics.csv, curve.csv
  bool resume = false;    // continue from run_dir's checkpoint
  std::string human_log;  // the human labeler's ranking log, read on resume (may not exist)
  dds::ParticipantOptions dds;
};

struct LearnerCounters {
  uint64_t chunks = 0, stale_chunks = 0, malformed_chunks = 0;
  uint64_t frames = 0, stale_frames = 0, malformed_frames = 0;
  uint64_t stale_feedback = 0, malformed_feedback = 0, republished = 0;
};

class LearnerNode {
 public:
  static StatusOr<std::unique_ptr<LearnerNode>> Create(const LearnerNodeOptions& options);
  ~LearnerNode();
  // Until the run is done (returns OK with finished() true), Stop(), or an error.
  Status Run(const std::atomic<bool>* stop_flag);
  void Stop() { loop_.Stop(); }
  bool finished() const { return phase_ == Phase::kDone; }
  const LearnerCounters& counters() const { return counters_; }
  int round() const { return round_; }
  const PpoLearner& ppo() const { return *ppo_; }
  const RewardModel& reward_model() const { return *reward_model_; }

 private:
  enum class Phase : uint8_t { kFeedback = 0, kTraining = 1, kDone = 2 };
  struct Actor {
    std::chrono::steady_clock::time_point last_seen;
    int envs = 1;
  };

  explicit LearnerNode(const LearnerNodeOptions& options);
  void OnChunk(const msg::RolloutChunk& chunk);
  void OnFrame(const msg::LabelFrame& frame);
  void OnRanking(const msg::ClusterRanking& ranking);
  void OnComparisons(const msg::Comparisons& comparisons);
  void OnStatus(const msg::NodeStatus& status);
  Status Tick();

  std::vector<std::string> LiveActors(int* envs) const;
  Status PublishWeights(bool with_rollout);
  Status StartRound();
  // asks `actors` for `wanted` states of the round, ids from `first_id`
  Status AskForStates(const std::vector<std::string>& actors, int wanted, uint64_t first_id);
  // the states lost actors still owed, asked of the live ones
  Status ReaskLostActors();
  Status StoreRoundStates();
  // the round's feedback if it is in the dataset (or was just added); false while waiting
  StatusOr<bool> TakeFeedback();
  Status FitAndBroadcast();
  // The reward model's agreement with the oracle on the round's states.
  RewardAgreement MeasureRoundAgreement();
  Status Train();
  Status EndPhase();
  void LogMetrics();
  void PublishStatus();
  Status Checkpoint();
  Status Restore();
  std::string Path(const std::string& name) const { return options_.run_dir + "/" + name; }
  double WallSeconds() const;
  double MeanRecentReturn() const;  // of the last eval_episodes episodes; NaN before any

  LearnerNodeOptions options_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::PolicyWeights>> weights_;
  std::unique_ptr<dds::Writer<msg::RewardModelWeights>> reward_weights_;
  std::unique_ptr<dds::Writer<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Writer<msg::NodeStatus>> status_;
  std::unique_ptr<dds::Reader<msg::RolloutChunk>> chunks_;
  std::unique_ptr<dds::Reader<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::ClusterRanking>> rankings_;
  std::unique_ptr<dds::Reader<msg::Comparisons>> comparisons_;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> statuses_;
  dds::TakeLoop loop_;

  std::unique_ptr<PpoLearner> ppo_;
  std::unique_ptr<RewardModel> reward_model_;
  std::unique_ptr<ComparisonDataset> dataset_;
  std::unique_ptr<RewardFitter> fitter_;
  std::unique_ptr<RewardModelSource> reward_source_;

  // the loop's position (checkpointed)
  Phase phase_ = Phase::kFeedback;
  int round_ = 0;
  int64_t steps_in_phase_ = 0;
  uint64_t weights_version_ = 0;  // the last PolicyWeights version published
  uint64_t reward_version_ = 0;
  double wall_before_ = 0;  // wall seconds of earlier sessions of this run
  std::deque<double> recent_returns_;
  uint64_t curve_rows_ = 0, metrics_rows_ = 0;

  // not checkpointed
  uint64_t accept_from_version_ = 0;  // chunks of versions >= this are of the current params
  int64_t published_update_ = -1;     // the PPO update whose parameters were last published
  bool human_log_checked_ = false;
  bool round_requested_ = false;
  struct RoundFrame {
    std::vector<float> state;
    double oracle_reward = 0;  // for the logs (metrics.csv), never trained on
    std::string actor;         // who sent it
  };
  std::map<uint64_t, RoundFrame> round_states_;        // the round's frames, by state id
  RewardAgreement heldout_agreement_, fit_agreement_;  // of the round's reward model (metrics.csv)
  bool round_states_stored_ = false;
  std::map<std::string, int> asked_;  // the round's actors: states asked of each
  int unasked_ = 0;                   // states lost actors owed that no one was asked for yet
  uint64_t round_first_id_ = 0;       // the first state id of the round's last request
  int round_requests_ = 0;
  std::chrono::steady_clock::time_point last_reask_check_{};
  std::optional<ClusterRanking> pending_ranking_;
  std::optional<ComparisonSet> pending_comparisons_;
  std::map<std::string, Actor> actors_;
  std::chrono::steady_clock::time_point started_, last_progress_, last_status_{};
  std::ofstream curve_, metrics_;
  LearnerCounters counters_;
};

}  // namespace clrvis
