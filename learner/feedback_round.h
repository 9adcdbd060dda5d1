// FeedbackRound: the feedback phase of one round of the CLRVis loop (learner/clrvis_loop.h):
// asks the actors for the round's states (one SampleRequest: the round's sample slots,
// core/sampling.h, dealt to the live actors that are not suspect, in id order), deals again the
// slots of an actor that went quiet or that sat on them past its progress deadline (a
// WorkLedger, learner/work_ledger.h; another request of the round, looked for at most once a
// second; the latter holder is held suspect in the roster until it delivers), keeps the
// frames that come (learner/round_states.h), and takes the round's feedback once all of the
// round's states are there: the states and the feedback go into the comparison dataset, whose
// fsync is the acknowledgement. The round's states are the same whoever sampled them, so what
// the dataset stores of a round does not depend on which actors took part. A resumed run asks
// for the round's states again even if its feedback was acknowledged (the round's logs read
// them), and first looks in the human labeler's log for a ranking of the round it resumed at
// that it never acknowledged: the ranking's states go into the dataset as the person saw them
// (the log carries them; a re-sampled state that differs is reported, and the person's kept).
// Not thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/actor_identities.h"
#include "core/feedback.h"
#include "core/ranking_log.h"
#include "core/sampling.h"
#include "core/status.h"
#include "learner/actor_roster.h"
#include "learner/comparison_dataset.h"
#include "learner/learner_config.h"
#include "learner/reward_ensemble.h"
#include "learner/reward_learning.h"
#include "learner/round_states.h"
#include "learner/work_ledger.h"

namespace clrvis {

class LoopOutputs;
struct LearnerCounters;

struct FeedbackRoundOptions {
  LearnerConfig config;
  uint64_t seed = 0;           // the run's: round r samples with SeedOf(seed, "round", {r})
  int slots = 1;               // sample slots per round
  uint64_t first_request = 0;  // the session's requests are numbered from here (above older ones)
  bool resume = false;
  std::string human_log;       // read once, at a resumed run's first round
  bool person_labels = false;  // no feedback deadline
};

class FeedbackRound {
 public:
  // All pointers outlive it. `identities`: whose certificate each actor id is (the loop's
  // bindings): each request's work names it, for the embedder's and labeler's frame gates.
  FeedbackRound(FeedbackRoundOptions options, ComparisonDataset* dataset, ActorRoster* roster,
                const ActorIdentities* identities, LoopOutputs* outputs, LearnerCounters* counters);

  // A new round: nothing asked yet. Frames of the round that came before are kept.
  void Begin(uint32_t round);
  // The round is over: its states are in the dataset with its feedback.
  void End() { states_.Clear(); }

  bool asked() const { return asked_; }
  // Asks `actors` (in id order) at `now_s` for the round's states, sampled with the policy
  // `policy_version`; the round's map joins the reward model `reward_model_version`.
  Status Ask(const std::vector<std::string>& actors, uint64_t policy_version,
             uint64_t reward_model_version, double now_s);
  // The round's states are all here: from when (for Waiting).
  void NoteComplete(double now_s) {
    if (complete_at_s_ < 0) complete_at_s_ = now_s;
  }
  // Asks again, by a new request, for the incomplete slots, each of its holder (the learner's
  // participant is new: the round's requests went with the old one), sampled with the policy
  // `policy_version` (the same parameters, published again).
  Status Republish(uint64_t policy_version, double now_s);
  // Deals the incomplete slots of asked actors that are not live, or are overdue (held
  // suspect from now), to other live actors; asks a round whose feedback is past
  // feedback_deadline_s again whole (looks at most once a second).
  Status Redeal(double now_s);
  // Asks an asked round again whole, every slot of its holder (or another if it is gone): the
  // frames go out again to every reader, and a node that missed them (it made a new
  // participant, `why`) gets them; the others keep one of each. Nothing before the round asked.
  Status AskAgainWhole(double now_s, const std::string& why);

  // Inputs of this round (the loop has checked the round). False: not one of its states.
  bool AddFrame(const LabelFrame& frame, double now_s);
  // Whether the frame's sample slot was asked of the actor that says it sent it (dealt, or a
  // copy) in this round: a frame of a slot not its own is not taken.
  bool OfferedTo(const LabelFrame& frame) const;
  void SetRanking(const ClusterRanking& ranking) { pending_ranking_ = ranking; }
  void SetComparisons(const ComparisonSet& set) { pending_comparisons_ = set; }

  // Whether the round's feedback is in the dataset (acknowledged before a restart, or just
  // added) and all of its states are here; false while any of them is on the way.
  StatusOr<bool> TakeFeedback();

  const RoundStates& states() const { return states_; }
  // What the round waits for at `now_s`, for the learner's status (a wait of the learner is
  // never silent): "round 3: 1200 of 2000 states in, asked 12 s ago", "round 3: its 2000
  // states are in; waiting 40 s for its feedback"; "" before the round asked.
  std::string Waiting(double now_s) const;
  // How well `reward` orders the round's states as their oracle rewards do (for metrics.csv).
  RewardAgreement Agreement(RewardEnsemble* reward) const;

 private:
  // who samples each of `slots` (learner/work_deal.h)
  std::vector<SampleWork> Deal(const std::vector<uint32_t>& slots,
                               const std::vector<std::string>& candidates, double now_s) const;
  // `work` dealt (in the ledger), `copies` asked of suspects besides (not held by them)
  Status Request(const std::vector<SampleWork>& work, double now_s,
                 const std::vector<SampleWork>& copies = {});
  // the round's rankings in the human log (read once, on resume; none otherwise)
  StatusOr<std::vector<HumanRanking>> LoggedHumanRankings();
  // the round's states not yet in the dataset, with `logged` in place of what came again
  Status StoreStates(const StateObservations& logged);

  FeedbackRoundOptions options_;
  ComparisonDataset* dataset_;
  ActorRoster* roster_;
  const ActorIdentities* identities_;
  LoopOutputs* outputs_;
  LearnerCounters* counters_;

  uint32_t round_ = 0;
  bool asked_ = false;
  double asked_at_s_ = 0;         // the round's first request
  double complete_at_s_ = -1;     // when all of its states were in (-1: not yet)
  double asked_whole_at_s_ = -1;  // the last time it was asked again whole
  bool human_log_checked_ = false;
  uint64_t next_request_;
  SampleRequest request_;  // the round's first request (the others differ in number and work)
  double last_redeal_check_s_ = -1e300;
  RoundStates states_;
  WorkLedger ledger_;  // who holds which of the round's sample slots
  std::optional<ClusterRanking> pending_ranking_;
  std::optional<ComparisonSet> pending_comparisons_;
};

}  // namespace clrvis
