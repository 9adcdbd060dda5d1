#include "learner/feedback_round.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>

#include "core/files.h"
#include "core/ranking_log.h"
#include "learner/clrvis_loop.h"

namespace clrvis {
namespace {

// seconds between two looks for asked actors that went quiet
constexpr double kReaskCheckSeconds = 1.0;

}  // namespace

FeedbackRound::FeedbackRound(const LearnerConfig& config, uint64_t seed, ComparisonDataset* dataset,
                             const ActorRoster* roster, LoopOutputs* outputs,
                             LearnerCounters* counters, bool resume, std::string human_log)
    : config_(config),
      seed_(seed),
      dataset_(dataset),
      roster_(roster),
      outputs_(outputs),
      counters_(counters),
      resume_(resume),
      human_log_(std::move(human_log)) {}

void FeedbackRound::Begin(uint32_t round) {
  round_ = round;
  asked_ = false;
  pending_ranking_.reset();
  pending_comparisons_.reset();
}

Status FeedbackRound::Ask(const std::vector<std::string>& actors, uint64_t policy_version) {
  policy_version_ = policy_version;
  states_.ClearRequests();
  // above every id the dataset holds, so a round asked again after a crash cannot reuse one
  const uint64_t first_id = RoundFirstStateId(round_, dataset_->MaxStateId());
  CLRVIS_RETURN_IF_ERROR(Request(actors, config_.states_per_round, first_id));
  asked_ = true;
  std::printf("learner: round %u: asked %zu actor(s) for %d states of policy %llu\n", round_,
              actors.size(), config_.states_per_round,
              static_cast<unsigned long long>(policy_version));
  std::fflush(stdout);
  return Status::Ok();
}

Status FeedbackRound::Request(const std::vector<std::string>& actors, int wanted,
                              uint64_t first_id) {
  SampleRequest r;
  r.round = round_;
  r.states_wanted = static_cast<uint32_t>(wanted);
  r.policy_version = policy_version_;
  r.seed = seed_ * 1000003 + round_ + static_cast<uint64_t>(states_.requests()) * 7777;
  r.mixed_policy = config_.mixed_policy;
  r.states_per_episode = static_cast<uint32_t>(config_.states_per_episode);
  r.actor_ids = actors;
  r.frame_readers = static_cast<uint32_t>(config_.frame_readers);
  r.first_state_id = first_id;
  CLRVIS_RETURN_IF_ERROR(outputs_->RequestStates(r));
  states_.Asked(actors, wanted, first_id);
  ++counters_->sample_requests;
  counters_->asked_actors = actors.size();
  return Status::Ok();
}

Status FeedbackRound::ReaskLostActors(double now_s) {
  if (now_s - last_reask_check_s_ < kReaskCheckSeconds) return Status::Ok();
  last_reask_check_s_ = now_s;
  if (pending_ranking_ || pending_comparisons_ ||
      states_.size() >= static_cast<size_t>(config_.states_per_round)) {
    return Status::Ok();  // the states came (the feedback too)
  }
  const auto is_live = [&](const std::string& actor) { return roster_->IsLive(actor, now_s); };
  for (const RoundStates::Quiet& q : states_.MarkQuiet(is_live)) {
    std::printf("learner: round %u: %s went quiet after %d of its %d states\n", round_,
                q.actor.c_str(), q.sent, q.share);
    ++counters_->lost_actors;
  }
  const std::vector<std::string> live = roster_->Live(now_s);
  if (states_.owed() == 0 || live.empty()) return Status::Ok();  // no one to ask yet
  const int owed = states_.TakeOwed();
  CLRVIS_RETURN_IF_ERROR(Request(live, owed, NextRequestFirstStateId(states_.last_first_id())));
  counters_->reasked_states += static_cast<uint64_t>(owed);
  std::printf("learner: round %u: asked %zu actor(s) for the %d states owed\n", round_, live.size(),
              owed);
  std::fflush(stdout);
  return Status::Ok();
}

void FeedbackRound::AddFrame(const LabelFrame& f) {
  states_.Add(f.state_id, {f.state, f.oracle_reward, f.actor_id});
}

bool FeedbackRound::AllKnown(const std::vector<uint64_t>& ids) const {
  return std::all_of(ids.begin(), ids.end(),
                     [this](uint64_t id) { return dataset_->HasState(id) || states_.Has(id); });
}

Status FeedbackRound::StoreStates() {
  std::vector<uint64_t> ids;
  for (const auto& [id, frame] : states_.frames()) {
    if (!dataset_->HasState(id)) ids.push_back(id);
  }
  if (ids.empty()) return Status::Ok();
  const int obs_dim = dataset_->obs_dim();
  Eigen::MatrixXd states(obs_dim, static_cast<Eigen::Index>(ids.size()));
  for (size_t k = 0; k < ids.size(); ++k) {
    const std::vector<float>& s = states_.frames().at(ids[k]).state;
    for (int i = 0; i < obs_dim; ++i) states(i, static_cast<Eigen::Index>(k)) = s[i];
  }
  return dataset_->AddStates(ids, states);
}

StatusOr<bool> FeedbackRound::TakeLoggedHumanRanking() {
  human_log_checked_ = true;
  if (human_log_.empty() || !PathExists(human_log_)) return false;
  CLRVIS_ASSIGN_OR_RETURN(std::vector<ClusterRanking> logged, LoggedRankingsOf(human_log_, round_));
  for (const ClusterRanking& r : logged) {
    if (dataset_->AddRanking(r).ok()) {
      std::printf("learner: round %u: took the person's ranking from %s\n", round_,
                  human_log_.c_str());
      return true;
    }
  }
  return false;
}

StatusOr<bool> FeedbackRound::TakeFeedback() {
  if (dataset_->HasFeedbackFor(round_)) return true;  // acknowledged before a restart
  if (resume_ && !human_log_checked_) {
    // a person's ranking the labeler logged but this learner never acknowledged
    CLRVIS_ASSIGN_OR_RETURN(bool took, TakeLoggedHumanRanking());
    if (took) return true;
  }
  if (pending_ranking_) {
    for (const auto& cluster : pending_ranking_->clusters) {
      if (!AllKnown(cluster)) return false;  // its frames are still on the way
    }
    CLRVIS_RETURN_IF_ERROR(StoreStates());
    const Status s = dataset_->AddRanking(*pending_ranking_);
    pending_ranking_.reset();
    if (s.ok() || s.code() == StatusCode::kAlreadyExists) return true;
    ++counters_->malformed_feedback;
    std::fprintf(stderr, "learner: round %u: ranking refused: %s\n", round_, s.ToString().c_str());
  }
  if (pending_comparisons_) {
    std::vector<uint64_t> ids;
    for (const Comparison& p : pending_comparisons_->pairs) {
      ids.push_back(p.first);
      ids.push_back(p.second);
    }
    if (!AllKnown(ids)) return false;
    CLRVIS_RETURN_IF_ERROR(StoreStates());
    const Status s = dataset_->AddComparisons(*pending_comparisons_);
    pending_comparisons_.reset();
    if (s.ok() || s.code() == StatusCode::kAlreadyExists) return true;
    ++counters_->malformed_feedback;
    std::fprintf(stderr, "learner: round %u: comparisons refused: %s\n", round_,
                 s.ToString().c_str());
  }
  return false;
}

}  // namespace clrvis
