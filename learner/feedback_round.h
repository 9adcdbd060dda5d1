// FeedbackRound: the feedback phase of one round of the CLRVis loop (learner/clrvis_loop.h):
// asks the live actors for the round's states (one SampleRequest split between them), asks the
// live ones again for what an actor that went quiet still owed (another request of the round,
// at most once a second), keeps the frames that come (learner/round_states.h), and takes the
// round's feedback once every state it names is there: the states and the feedback go into the
// comparison dataset, whose fsync is the acknowledgement. A resumed run first looks in the
// human labeler's log for a ranking of the round it resumed at that it never acknowledged.
// Not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/feedback.h"
#include "core/sampling.h"
#include "core/status.h"
#include "learner/actor_roster.h"
#include "learner/comparison_dataset.h"
#include "learner/learner_config.h"
#include "learner/round_states.h"

namespace clrvis {

class LoopOutputs;
struct LearnerCounters;

class FeedbackRound {
 public:
  // All pointers outlive it. If `resume`, `human_log` is read once, at the first round.
  FeedbackRound(const LearnerConfig& config, uint64_t seed, ComparisonDataset* dataset,
                const ActorRoster* roster, LoopOutputs* outputs, LearnerCounters* counters,
                bool resume, std::string human_log);

  // A new round: nothing asked yet. Frames of the round that came before are kept.
  void Begin(uint32_t round);
  // The round is over: its states are in the dataset with its feedback.
  void End() { states_.Clear(); }

  bool asked() const { return asked_; }
  // Asks `actors` for the round's states, to be sampled with policy `policy_version`.
  Status Ask(const std::vector<std::string>& actors, uint64_t policy_version);
  // Asks the live actors for the states quiet ones still owed (at most once a second).
  Status ReaskLostActors(double now_s);

  // Inputs of this round (the loop has checked the round).
  void AddFrame(const LabelFrame& frame);
  void SetRanking(const ClusterRanking& ranking) { pending_ranking_ = ranking; }
  void SetComparisons(const ComparisonSet& set) { pending_comparisons_ = set; }

  // Whether the round's feedback is in the dataset (acknowledged before a restart, or just
  // added); false while it or the frames it names are on the way.
  StatusOr<bool> TakeFeedback();

  const RoundStates& states() const { return states_; }

 private:
  Status Request(const std::vector<std::string>& actors, int wanted, uint64_t first_id);
  StatusOr<bool> TakeLoggedHumanRanking();
  Status StoreStates();
  bool AllKnown(const std::vector<uint64_t>& ids) const;

  LearnerConfig config_;
  uint64_t seed_;
  ComparisonDataset* dataset_;
  const ActorRoster* roster_;
  LoopOutputs* outputs_;
  LearnerCounters* counters_;
  bool resume_;
  std::string human_log_;

  uint32_t round_ = 0;
  bool asked_ = false;
  bool human_log_checked_ = false;
  uint64_t policy_version_ = 0;  // of the round's requests
  double last_reask_check_s_ = -1e300;
  RoundStates states_;
  std::optional<ClusterRanking> pending_ranking_;
  std::optional<ComparisonSet> pending_comparisons_;
};

}  // namespace clrvis
