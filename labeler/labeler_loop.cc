#include "labeler/labeler_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/random.h"
#include "core/task_spec.h"
#include "labeler/drlhp.h"
#include "labeler/simulated_human.h"

namespace clrvis {

StatusOr<std::unique_ptr<LabelerLoop>> LabelerLoop::Create(const LabelerLoopOptions& o,
                                                           const Clock* clock) {
  CLRVIS_RETURN_IF_ERROR(o.config.Validate("labeler options"));
  std::unique_ptr<LabelerLoop> loop(new LabelerLoop(o, clock));
  if (!o.env.empty()) {
    CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* task, FindTask(o.env));
    loop->obs_dim_ = static_cast<size_t>(task->obs_dim);
  }
  if (o.config.kind == LabelerKind::kDrlhp && o.config.drlhp.mode == DrlhpMode::kSchedule) {
    CLRVIS_ASSIGN_OR_RETURN(loop->schedule_, DrlhpSchedule(o.config.drlhp.schedule));
  }
  return loop;
}

void LabelerLoop::OnFrame(const LabelFrame& frame) {
  bool finite = std::isfinite(frame.oracle_reward);
  for (float x : frame.state) finite = finite && std::isfinite(x);
  if (!finite || frame.state.empty() || (obs_dim_ != 0 && frame.state.size() != obs_dim_)) {
    ++malformed_frames_;  // never applied
    return;
  }
  Known k{frame.round, frame.oracle_reward, {}, {}};
  if (person()) k.png = frame.image_png;
  if (person() || by_disagreement()) k.state = frame.state;
  known_[frame.state_id] = std::move(k);
}

void LabelerLoop::OnMap(const StateMap& map) {
  if (static_cast<int64_t>(map.round) <= last_round_) return;  // old or repeated
  // a DRLHP labeler compares states and needs no positions: the embedder sends it none
  const bool states_only = map.xy.empty() && options_.config.compares();
  if (map.state_ids.empty() || !(map.has_positions() || states_only)) {
    ++malformed_maps_;
    return;
  }
  pending_ = map;
  pending_since_s_ = clock_->Seconds();
}

void LabelerLoop::OnRewardModel(const StatusOr<RewardNetWeights>& weights) {
  if (!weights.ok() || (obs_dim_ != 0 && weights->spec.input != static_cast<int>(obs_dim_))) {
    ++dropped_reward_models_;  // never applied
    return;
  }
  if (reward_model_ && weights->version <= reward_model_->version) return;  // old or repeated
  reward_model_ = *weights;
}

bool LabelerLoop::WaitsForRewardModel(const StateMap& map) const {
  return by_disagreement() && map.reward_model_version > 0 &&
         (!reward_model_ || reward_model_->version != map.reward_model_version);
}

size_t LabelerLoop::KnownOf(const StateMap& map) const {
  size_t known = 0;
  for (uint64_t id : map.state_ids) known += known_.count(id);
  return known;
}

Status LabelerLoop::Tick(LabelerOutputs* outputs) {
  if (!failure_.ok()) return failure_;
  if (!pending_) return Status::Ok();
  const size_t known = KnownOf(*pending_);
  const size_t states = pending_->state_ids.size();
  const bool all = known == states;
  const bool waited = clock_->Seconds() - pending_since_s_ >= options_.config.frame_timeout_s;
  if (WaitsForRewardModel(*pending_)) {
    // the learner publishes the model before it asks for the round: it is on its way
    if (!waited) return Status::Ok();
    failure_ = FailedPrecondition(
        "round " + std::to_string(pending_->round) + "'s map names reward model v" +
        std::to_string(pending_->reward_model_version) + ", which did not come within " +
        "labeler.frame_timeout_s (" +
        (reward_model_ ? "the last was v" + std::to_string(reward_model_->version) : "none came") +
        "): its queries cannot be chosen");
    return failure_;
  }
  if (!all && !waited) return Status::Ok();
  if (known < 2 && !person()) {
    // nothing to cluster or compare: the labeler missed the round's frames (they are volatile;
    // its discovery of the actors had not finished). Not answered here: the learner asks the
    // round again whole once its feedback is late (learner.feedback_deadline_s), and that map
    // is taken (this one is not remembered as answered). A person's page stops the run instead.
    degraded_ = "round " + std::to_string(pending_->round) + "'s map came with " +
                std::to_string(known) + " of its " + std::to_string(states) +
                " frames: not labelled; waiting for the round to be asked again";
    std::printf("labeler: %s\n", degraded_.c_str());
    std::fflush(stdout);
    pending_.reset();
    return Status::Ok();
  }
  degraded_.clear();
  if (!all) {
    degraded_ = "round " + std::to_string(pending_->round) + " was labelled without " +
                std::to_string(states - known) + " of its " + std::to_string(states) +
                " frames (they never came)";
    std::printf(
        "labeler: round %u: frames of %zu of %zu mapped states never came; labelling "
        "the rest\n",
        pending_->round, states - known, states);
  }
  const StateMap map = std::move(*pending_);
  pending_.reset();
  last_round_ = map.round;
  if (Status s = person() ? Show(map, outputs) : Answer(map, outputs); !s.ok()) {
    // the learner waits for this round's feedback, so going on would stall the run: the node
    // stops with the reason instead (`clrvis run` then stops the run and names this log)
    failure_ = Status(s.code(),
                      "round " + std::to_string(map.round) + " cannot be labelled: " + s.message());
    return failure_;
  }
  // forget the rewards of rounds before this one
  for (auto it = known_.begin(); it != known_.end();) {
    it = it->second.round < map.round ? known_.erase(it) : std::next(it);
  }
  return Status::Ok();
}

Status LabelerLoop::Answer(const StateMap& map, LabelerOutputs* outputs) {
  const LabelerConfig& c = options_.config;
  std::vector<MapPoint> points;
  const bool placed = !map.xy.empty();
  for (size_t i = 0; i < map.state_ids.size(); ++i) {
    auto it = known_.find(map.state_ids[i]);
    if (it == known_.end()) continue;
    points.push_back({map.state_ids[i], placed ? map.xy[2 * i] : 0.f,
                      placed ? map.xy[2 * i + 1] : 0.f, it->second.oracle});
  }
  if (c.kind == LabelerKind::kSimulated) {
    CLRVIS_ASSIGN_OR_RETURN(ClusterRanking ranking,
                            SimulatedHumanRanking(points, c.simulated_human, map.round,
                                                  options_.labeler_id, options_.seed));
    CLRVIS_RETURN_IF_ERROR(outputs->SendRanking(ranking));
    std::printf("labeler: round %u ranked %zu clusters (%lld implied comparisons), %.0f s\n",
                map.round, ranking.clusters.size(),
                static_cast<long long>(ranking.NumImpliedComparisons()), ranking.human_seconds);
    last_ranking_ = std::move(ranking);
  } else {
    CLRVIS_ASSIGN_OR_RETURN(const int64_t count, PairsAsked(map.round));
    std::vector<LabeledState> states;
    for (const MapPoint& p : points) states.push_back({p.state_id, p.oracle_reward});
    // the round's own stream: a restarted labeler draws the pairs one that never stopped would
    std::mt19937_64 rng(SeedOf(options_.seed, "drlhp", {map.round}));
    ComparisonSet set;
    if (by_disagreement() && map.reward_model_version > 0) {  // before the first model: uniform
      CLRVIS_ASSIGN_OR_RETURN(const std::vector<std::vector<float>> predicted,
                              MembersRewards(states));
      CLRVIS_ASSIGN_OR_RETURN(
          set, DrlhpLabelByDisagreement(states, predicted, count, c.drlhp.candidates,
                                        c.drlhp.teacher, c.drlhp.seconds_per_comparison, map.round,
                                        options_.labeler_id, &rng));
    } else {
      CLRVIS_ASSIGN_OR_RETURN(
          set, DrlhpLabel(states, count, c.drlhp.teacher, c.drlhp.seconds_per_comparison, map.round,
                          options_.labeler_id, &rng));
    }
    CLRVIS_RETURN_IF_ERROR(outputs->SendComparisons(set));
    const bool disputed = by_disagreement() && map.reward_model_version > 0;
    std::printf("labeler: round %u: %zu DRLHP comparisons%s, %.0f s\n", map.round, set.pairs.size(),
                disputed ? (" (the most disputed of " + std::to_string(count * c.drlhp.candidates) +
                            " by " + std::to_string(reward_model_->members()) + " reward models)")
                               .c_str()
                         : "",
                set.human_seconds);
    last_comparisons_ = std::move(set);
  }
  std::fflush(stdout);
  ++answered_;
  return Status::Ok();
}

StatusOr<std::vector<std::vector<float>>> LabelerLoop::MembersRewards(
    const std::vector<LabeledState>& states) const {
  const RewardNetWeights& w = *reward_model_;  // the map's version (WaitsForRewardModel)
  const int d = w.spec.input;
  nn::MatX<float> batch(d, static_cast<Eigen::Index>(states.size()));
  for (size_t i = 0; i < states.size(); ++i) {
    const std::vector<float>& state = known_.at(states[i].id).state;
    if (state.size() != static_cast<size_t>(d)) {
      return InvalidArgument("state " + std::to_string(states[i].id) + " has " +
                             std::to_string(state.size()) + " values for a reward model of " +
                             std::to_string(d) + " inputs");
    }
    for (int j = 0; j < d; ++j) batch(j, static_cast<Eigen::Index>(i)) = state[j];
  }
  std::vector<std::vector<float>> predicted;
  for (int k = 0; k < w.members(); ++k) {
    CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<RewardNet> net, RewardNet::FromWeights(w.Member(k)));
    nn::VecX<float> r;
    net->Predict(batch, &r);
    predicted.emplace_back(r.data(), r.data() + r.size());
  }
  return predicted;
}

StatusOr<int64_t> LabelerLoop::PairsAsked(uint32_t round) const {
  const DrlhpLabelerConfig& d = options_.config.drlhp;
  int64_t count = 0;
  if (d.mode == DrlhpMode::kEqualTime) {
    count = EqualTimeComparisons(d.clrvis_seconds_per_round, d.seconds_per_comparison);
  } else {
    // by the map's round, not by how many maps this process answered: a labeler restarted
    // with a resumed run starts at a later round
    count = round < schedule_.size() ? schedule_[round] : 0;
  }
  if (count < 1) {  // the learner would wait for them (configs with such rounds are refused)
    return FailedPrecondition("the DRLHP schedule gives round " + std::to_string(round) +
                              " no comparisons");
  }
  return count;
}

Status LabelerLoop::ShowPairs(const StateMap& map, LabelerOutputs* outputs) {
  const DrlhpLabelerConfig& d = options_.config.drlhp;
  CLRVIS_ASSIGN_OR_RETURN(const int64_t count, PairsAsked(map.round));
  std::vector<LabeledState> states;
  for (uint64_t id : map.state_ids) {
    if (known_.count(id)) states.push_back({id, 0.0});  // a person never sees a reward
  }
  if (states.size() < 2) return InvalidArgument("a person needs at least two states to compare");
  // the pairs DRLHP's own labeler would ask, from the round's own stream
  std::mt19937_64 rng(SeedOf(options_.seed, "drlhp", {map.round}));
  std::vector<std::pair<size_t, size_t>> pairs;
  if (by_disagreement() && map.reward_model_version > 0) {
    CLRVIS_ASSIGN_OR_RETURN(const std::vector<std::vector<float>> predicted,
                            MembersRewards(states));
    CLRVIS_ASSIGN_OR_RETURN(pairs, DisputedPairs(predicted, count, d.candidates, &rng));
  } else {
    pairs = UniformPairs(states.size(), count, &rng);
  }
  std::vector<std::pair<uint64_t, uint64_t>> ids;
  std::unordered_map<uint64_t, ComparedState> shown;
  for (const auto& [a, b] : pairs) {
    ids.emplace_back(states[a].id, states[b].id);
    for (uint64_t id : {states[a].id, states[b].id}) {
      const Known& k = known_.at(id);
      shown[id] = {k.png, k.state};
    }
  }
  CLRVIS_RETURN_IF_ERROR(outputs->ShowPairsToPerson(map.round, std::move(ids), std::move(shown)));
  shown_round_ = map.round;
  shown_since_s_ = clock_->Seconds();
  shown_at_ = std::time(nullptr);
  ++answered_;
  return Status::Ok();
}

Status LabelerLoop::Show(const StateMap& map, LabelerOutputs* outputs) {
  if (options_.config.compares()) return ShowPairs(map, outputs);
  std::vector<HumanMapState> states;
  for (size_t i = 0; i < map.state_ids.size(); ++i) {
    auto it = known_.find(map.state_ids[i]);
    if (it == known_.end()) continue;
    states.push_back({std::to_string(map.state_ids[i]), map.xy[2 * i], map.xy[2 * i + 1],
                      it->second.png, it->second.state});
  }
  CLRVIS_RETURN_IF_ERROR(outputs->ShowToPerson(map.round, std::move(states)));
  shown_round_ = map.round;
  shown_since_s_ = clock_->Seconds();
  shown_at_ = std::time(nullptr);
  ++answered_;
  return Status::Ok();
}

NodeReport LabelerLoop::Report(const PersonProgress* person) const {
  NodeReport r;
  r.role = "labeler";
  r.node_id = options_.labeler_id;
  r.round = last_round_ < 0 ? 0 : static_cast<uint32_t>(last_round_);
  r.health = Health::kOk;
  uint64_t waiting_for_person_s = 0;
  if (pending_ && WaitsForRewardModel(*pending_)) {
    r.detail = "round " + std::to_string(pending_->round) + "'s map: waiting for reward model v" +
               std::to_string(pending_->reward_model_version) + " to choose its queries";
    if (clock_->Seconds() - pending_since_s_ > 5) r.health = Health::kDegraded;
  } else if (pending_) {
    const size_t states = pending_->state_ids.size();
    r.detail = "round " + std::to_string(pending_->round) + "'s map: waiting for " +
               std::to_string(states - KnownOf(*pending_)) + " of its " + std::to_string(states) +
               " frames";
    if (clock_->Seconds() - pending_since_s_ > 5) r.health = Health::kDegraded;
  } else if (person != nullptr && shown_round_ >= 0 && person->ranked_round < shown_round_) {
    char when[32];
    std::strftime(when, sizeof(when), "%H:%M:%S", std::localtime(&shown_at_));
    waiting_for_person_s = static_cast<uint64_t>(std::max(0.0, clock_->Seconds() - shown_since_s_));
    r.detail = "round " + std::to_string(shown_round_) +
               " is on the page: waiting for a person since " + when;
  } else {
    r.detail = last_round_ < 0
                   ? "waiting for the first map"
                   : "round " + std::to_string(last_round_) + " answered; waiting for the next map";
  }
  if (!degraded_.empty()) {
    r.health = Health::kDegraded;
    r.detail = degraded_ + "; " + r.detail;
  }
  if (!failure_.ok()) {
    r.health = Health::kDegraded;
    r.detail = failure_.message();
  }
  r.Add("maps_answered", static_cast<uint64_t>(answered_));
  r.Add("malformed_maps", malformed_maps_);
  r.Add("malformed_frames", malformed_frames_);
  r.Add("known_frames", known_.size());
  if (by_disagreement()) r.Add("dropped_reward_models", dropped_reward_models_);
  if (person != nullptr) {
    r.Add("rankings_logged", person->rankings_logged);
    r.Add("waiting_for_person_s", waiting_for_person_s);
    r.Add(kPagePortCounter, static_cast<uint64_t>(person->page_port));
    if (shown_round_ >= 0) r.Add(kPageRoundCounter, static_cast<uint64_t>(shown_round_));
  }
  return r;
}

}  // namespace clrvis
