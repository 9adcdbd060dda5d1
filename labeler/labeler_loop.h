// LabelerLoop: the labeler's logic without DDS or HTTP — frames and maps in as plain values,
// feedback out through LabelerOutputs, time from an injected clock. labeler/labeler_node.h wires
// it to DDS and, for a person, to the web page. One thread at a time.
//
// - Frames (OnFrame): it keeps the oracle reward of every frame of the current rounds (the
//   simulated labelers may see it; nothing else does), and for a person the image and the
//   observation. A frame whose state is not the env's size or not finite is counted
//   (malformed_frames) and never applied.
// - Maps (OnMap): one answer per round: a repeated or older map is dropped; one with no states,
//   or positions that do not match them (none is fine for DRLHP), is counted (malformed_maps).
// - Tick: a map whose frames are all in is answered; one still missing some waits for them up
//   to labeler.frame_timeout_s, then is answered with the states it knows, and the report says
//   so (DEGRADED until a whole round); a simulated labeler that knows fewer than 2 of them
//   answers nothing and waits for the round to be asked again (DEGRADED, saying so). The answer:
//   the simulated CLRVis human's ClusterRanking, DRLHP's Comparisons (as many as the equal-time
//   budget or the schedule gives the map's round, pairs drawn from the round's own random stream,
//   uniformly or, with query_selection: disagreement, the most disputed by the reward model's
//   members: labeler/drlhp.h), or for a person the map shown on the page (with labeler.human.task:
//   compare, the pairs DRLHP's own labeler would ask, to compare on the page). A round that cannot
//   be answered is the loop's failure: the learner waits for it, so the node stops with the reason.
// - Reward models (OnRewardModel): selection by disagreement answers a map only with the reward
//   model it names (the learner publishes it before it asks for the round); one that has not
//   come within labeler.frame_timeout_s is the loop's failure (a restarted labeler gets it again:
//   the topic is transient-local). Round 0's map names none: its pairs are drawn uniformly.
// - Report: what it does (waiting for the first map, for a map's frames, for a person since
//   when), DEGRADED while a map waits over 5 s for its frames, after a round labelled without
//   some of them, and on a failure.
#pragma once

#include <cstdint>
#include <ctime>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/clock.h"
#include "core/feedback.h"
#include "core/nn/reward_net.h"
#include "core/node_report.h"
#include "core/sampling.h"
#include "core/state_map.h"
#include "core/status.h"
#include "labeler/compare_server.h"
#include "labeler/drlhp.h"
#include "labeler/human_server.h"
#include "labeler/labeler_config.h"

namespace clrvis {

struct LabelerLoopOptions {
  LabelerConfig config;
  uint64_t seed = 0;
  std::string labeler_id = "labeler-0";
  std::string env;  // the run's environment (its observation size is checked); empty: none
};

class LabelerOutputs {
 public:
  virtual ~LabelerOutputs() = default;
  virtual Status SendRanking(const ClusterRanking& ranking) = 0;
  virtual Status SendComparisons(const ComparisonSet& set) = 0;
  // the human kind: the round's map on the page
  virtual Status ShowToPerson(uint32_t round, std::vector<HumanMapState> states) = 0;
  // the human kind comparing (labeler.human.task: compare): the round's pairs on the page, the
  // states they name with their frames and observations
  virtual Status ShowPairsToPerson(uint32_t round, std::vector<std::pair<uint64_t, uint64_t>> pairs,
                                   std::unordered_map<uint64_t, ComparedState> states) = 0;
};

// What the node knows of a person's rankings (set on the page's HTTP threads).
struct PersonProgress {
  int64_t ranked_round = -1;
  uint64_t rankings_logged = 0;
  int page_port = 0;  // the labeling page's (the launcher shows its address from the report)
};

class LabelerLoop {
 public:
  static StatusOr<std::unique_ptr<LabelerLoop>> Create(const LabelerLoopOptions& options,
                                                       const Clock* clock);

  void OnFrame(const LabelFrame& frame);
  void OnMap(const StateMap& map);
  // The learner's reward model (every member's weights): a DRLHP labeler that selects its
  // queries by disagreement keeps the newest; one of the wrong input size or that did not
  // parse is counted (dropped_reward_models) and never applied.
  void OnRewardModel(const StatusOr<RewardNetWeights>& weights);
  // Answers the pending map once it may; an error is the loop's failure (failure()).
  Status Tick(LabelerOutputs* outputs);
  // A failure from outside (a person's ranking that could not be logged): reported, and the
  // node stops.
  void Fail(const Status& failure) { failure_ = failure; }

  // role labeler, its round, health and detail; counters maps_answered, malformed_maps,
  // malformed_frames, known_frames (and for a person rankings_logged, waiting_for_person_s)
  NodeReport Report(const PersonProgress* person = nullptr) const;
  int answered() const { return answered_; }
  const Status& failure() const { return failure_; }
  // the simulated kinds' last answer (published again by a new participant)
  const std::optional<ClusterRanking>& last_ranking() const { return last_ranking_; }
  const std::optional<ComparisonSet>& last_comparisons() const { return last_comparisons_; }

 private:
  LabelerLoop(const LabelerLoopOptions& options, const Clock* clock)
      : options_(options), clock_(clock) {}
  bool person() const { return options_.config.kind == LabelerKind::kHuman; }
  bool by_disagreement() const {
    return options_.config.compares() &&
           options_.config.drlhp.query_selection == QuerySelection::kDisagreement;
  }
  // the comparisons DRLHP asks in `round` (its equal-time budget or its schedule's)
  StatusOr<int64_t> PairsAsked(uint32_t round) const;
  // a person comparing: the round's pairs on the page
  Status ShowPairs(const StateMap& map, LabelerOutputs* outputs);
  // the map names a reward model this labeler needs and does not have yet
  bool WaitsForRewardModel(const StateMap& map) const;
  // each member's reward of each of `states` (known frames), by the reward model of the map
  StatusOr<std::vector<std::vector<float>>> MembersRewards(
      const std::vector<LabeledState>& states) const;
  Status Answer(const StateMap& map, LabelerOutputs* outputs);
  Status Show(const StateMap& map, LabelerOutputs* outputs);
  size_t KnownOf(const StateMap& map) const;

  LabelerLoopOptions options_;
  const Clock* clock_;
  size_t obs_dim_ = 0;  // the env's; 0 if the env is not known (not checked)
  std::vector<int64_t> schedule_;
  struct Known {
    uint32_t round;
    double oracle;             // for the simulated labelers only
    std::vector<uint8_t> png;  // for the human kind only
    std::vector<float> state;  // for the human kind (logged with a ranking) and DRLHP's
                               // selection by disagreement (the members' rewards of it)
  };
  std::optional<RewardNetWeights> reward_model_;  // the newest (selection by disagreement)
  uint64_t dropped_reward_models_ = 0;
  std::map<uint64_t, Known> known_;  // state id -> what the round's frame said
  std::optional<StateMap> pending_;
  double pending_since_s_ = 0;
  int64_t last_round_ = -1;
  Status failure_;
  std::optional<ClusterRanking> last_ranking_;
  std::optional<ComparisonSet> last_comparisons_;
  int answered_ = 0;
  std::string degraded_;      // the last round was labelled without some of its frames
  int64_t shown_round_ = -1;  // the human kind: the round on the page, since when
  double shown_since_s_ = 0;
  std::time_t shown_at_ = 0;
  uint64_t malformed_maps_ = 0;    // no states, or positions that do not match them
  uint64_t malformed_frames_ = 0;  // a state of the wrong size, or values that are not finite
};

}  // namespace clrvis
