#include "learner/feedback_round.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cstdio>
#include <set>

#include "core/files.h"
#include "core/random.h"
#include "core/ranking_log.h"
#include "learner/learner_counters.h"
#include "learner/loop_outputs.h"
#include "learner/work_deal.h"

namespace clrvis {
namespace {

// The dataset refused the feedback itself (malformed, naming states that are not the round's,
// or already stored); anything else (a write or sync that failed, damaged data) is the
// learner's to stop on: the labeler answered its round once and will not send it again.
bool IsRefusal(const Status& s) {
  return s.code() == StatusCode::kInvalidArgument || s.code() == StatusCode::kAlreadyExists;
}

// seconds between two looks for asked actors that went quiet or sit on their slots
constexpr double kRedealCheckSeconds = 1.0;

}  // namespace

FeedbackRound::FeedbackRound(FeedbackRoundOptions options, ComparisonDataset* dataset,
                             ActorRoster* roster, const ActorIdentities* identities,
                             LoopOutputs* outputs, LearnerCounters* counters)
    : options_(std::move(options)),
      dataset_(dataset),
      roster_(roster),
      identities_(identities),
      outputs_(outputs),
      counters_(counters),
      next_request_(options_.first_request),
      ledger_(WorkDeadlines{options_.config.progress_deadline_s}) {}

void FeedbackRound::Begin(uint32_t round) {
  round_ = round;
  asked_ = false;
  states_.Begin(round, options_.slots, options_.config.states_per_round);
  ledger_.Clear();
  complete_at_s_ = -1;
  asked_whole_at_s_ = -1;
  pending_ranking_.reset();
  pending_comparisons_.reset();
}

Status FeedbackRound::Ask(const std::vector<std::string>& actors, uint64_t policy_version,
                          uint64_t reward_model_version, double now_s) {
  const LearnerConfig& c = options_.config;
  request_ = SampleRequest();
  request_.round = round_;
  request_.states_wanted = static_cast<uint32_t>(c.states_per_round);
  request_.slots = static_cast<uint32_t>(options_.slots);
  request_.policy_version = policy_version;
  request_.seed = SeedOf(options_.seed, "round", {round_});
  request_.mixed_policy = c.mixed_policy;
  request_.random_policy = round_ == 0 && c.random_first_round();
  request_.states_per_episode = static_cast<uint32_t>(c.states_per_episode);
  request_.frame_readers = static_cast<uint32_t>(c.frame_readers);
  request_.reward_model_version = reward_model_version;
  // the incomplete slots (a resumed round has some complete), dealt in id order
  std::vector<uint32_t> slots;
  for (int k = 0; k < options_.slots; ++k) {
    if (!states_.complete(static_cast<uint32_t>(k))) slots.push_back(static_cast<uint32_t>(k));
  }
  std::vector<SampleWork> work = Deal(slots, actors, now_s), copies;
  for (const auto& [k, actor] : ProbationCopies(work.size(), roster_->OnProbation(now_s))) {
    copies.push_back({work[k].slot, actor});
  }
  CLRVIS_RETURN_IF_ERROR(Request(work, now_s, copies));
  asked_ = true;
  asked_at_s_ = now_s;
  std::printf(
      "learner: round %u: asked %zu actor(s) for %d states (%d sample slots) of policy "
      "%llu\n",
      round_, actors.size(), c.states_per_round, options_.slots,
      static_cast<unsigned long long>(policy_version));
  std::fflush(stdout);
  return Status::Ok();
}

std::vector<SampleWork> FeedbackRound::Deal(const std::vector<uint32_t>& slots,
                                            const std::vector<std::string>& candidates,
                                            double now_s) const {
  const std::vector<std::string> to = DealUnits(slots, candidates, ledger_, *roster_, now_s);
  std::vector<SampleWork> work;
  for (size_t i = 0; i < slots.size(); ++i) work.push_back({slots[i], to[i]});
  return work;
}

Status FeedbackRound::Request(const std::vector<SampleWork>& work, double now_s,
                              const std::vector<SampleWork>& copies) {
  SampleRequest r = request_;
  r.request = next_request_++;
  r.work = work;
  r.work.insert(r.work.end(), copies.begin(), copies.end());
  // the certificate each actor's frames are to come under (none without DDS Security)
  for (SampleWork& w : r.work) {
    const std::string* owner = identities_->OwnerOf(w.actor_id);
    w.identity = owner != nullptr ? *owner : "";
  }
  std::set<std::string> asked;
  for (const SampleWork& w : work) {
    ledger_.Deal(w.slot, w.actor_id, now_s);
    asked.insert(w.actor_id);
  }
  for (const SampleWork& w : copies) ledger_.Offer(w.slot, w.actor_id);
  CLRVIS_RETURN_IF_ERROR(outputs_->RequestStates(r));
  states_.CountRequest();
  ++counters_->sample_requests;
  counters_->asked_actors = asked.size();
  return Status::Ok();
}

Status FeedbackRound::Republish(uint64_t policy_version, double now_s) {
  if (!asked_) return Status::Ok();
  request_.policy_version = policy_version;
  std::vector<SampleWork> work;
  for (int k = 0; k < options_.slots; ++k) {
    const uint32_t slot = static_cast<uint32_t>(k);
    const std::string& holder = ledger_.HolderOf(slot);
    if (!states_.complete(slot) && !holder.empty()) work.push_back({slot, holder});
  }
  return Request(work, now_s);
}

Status FeedbackRound::AskAgainWhole(double now_s, const std::string& why) {
  if (!asked_) return Status::Ok();
  const std::vector<std::string> candidates = roster_->Dealable(now_s);
  if (candidates.empty()) return Status::Ok();
  std::vector<uint32_t> slots;
  for (int k = 0; k < options_.slots; ++k) slots.push_back(static_cast<uint32_t>(k));
  const std::vector<SampleWork> work = Deal(slots, candidates, now_s);
  std::printf("learner: round %u: %s: the round's states asked again\n", round_, why.c_str());
  std::fflush(stdout);
  asked_whole_at_s_ = now_s;
  ++counters_->reasked_rounds;
  return Request(work, now_s);
}

Status FeedbackRound::Redeal(double now_s) {
  if (!asked_ || now_s - last_redeal_check_s_ < kRedealCheckSeconds) return Status::Ok();
  last_redeal_check_s_ = now_s;
  const double deadline = options_.config.feedback_deadline_s;
  const double since = std::max(complete_at_s_, asked_whole_at_s_);
  if (complete_at_s_ >= 0 && !options_.person_labels && now_s - since > deadline) {
    char why[160];
    std::snprintf(why, sizeof(why),
                  "no feedback %.0f s after its states were in (learner.feedback_deadline_s "
                  "%.0f), for a node that missed their frames",
                  now_s - complete_at_s_, deadline);
    return AskAgainWhole(now_s, why);
  }
  const std::vector<std::string> overdue = ledger_.Overdue(now_s);
  std::set<std::string> lost, late;
  std::vector<uint32_t> slots;  // to deal again, in slot order
  for (int k = 0; k < options_.slots; ++k) {
    const uint32_t slot = static_cast<uint32_t>(k);
    const std::string& holder = ledger_.HolderOf(slot);
    if (states_.complete(slot) || holder.empty()) continue;
    if (!roster_->IsLive(holder, now_s)) {
      lost.insert(holder);
    } else if (std::find(overdue.begin(), overdue.end(), holder) != overdue.end()) {
      late.insert(holder);
    } else {
      continue;
    }
    slots.push_back(slot);
  }
  if (slots.empty()) return Status::Ok();
  for (const std::string& actor : late) {
    std::printf(
        "learner: round %u: %s delivered nothing of its sample slots for %.1f s (its deadline "
        "%.1f s): suspect until it delivers; its slots go to another actor\n",
        round_, actor.c_str(), ledger_.IdleOf(actor, now_s), ledger_.DeadlineOf(actor));
    roster_->Suspect(actor, now_s);
  }
  const std::vector<std::string> candidates = roster_->Dealable(now_s);
  if (candidates.empty()) return Status::Ok();  // no one to ask yet
  for (const std::string& actor : lost) {
    std::printf("learner: round %u: %s went quiet before its sample slots were complete\n", round_,
                actor.c_str());
  }
  // (each holder is gone or now suspect: its slots go to another actor)
  const std::vector<SampleWork> work = Deal(slots, candidates, now_s);
  int owed = 0;
  for (uint32_t slot : slots) owed += states_.share(slot) - states_.received(slot);
  counters_->lost_actors += lost.size();
  counters_->overdue_actors += late.size();
  CLRVIS_RETURN_IF_ERROR(Request(work, now_s));
  counters_->reasked_states += static_cast<uint64_t>(owed);
  std::printf("learner: round %u: gave %zu sample slot(s) (%d states owed) to %zu actor(s)\n",
              round_, slots.size(), owed, candidates.size());
  std::fflush(stdout);
  return Status::Ok();
}

bool FeedbackRound::OfferedTo(const LabelFrame& f) const {
  return ledger_.WasOffered(PlaceOf(f.state_id).slot, f.actor_id);
}

bool FeedbackRound::AddFrame(const LabelFrame& f, double now_s) {
  const size_t before = states_.size();
  if (!states_.Add(f.state_id, {f.state, f.oracle_reward, f.actor_id})) return false;
  if (states_.size() > before) {  // a state not seen before: its slot moved
    const uint32_t slot = PlaceOf(f.state_id).slot;
    ledger_.Moved(slot, now_s);
    if (states_.complete(slot)) ledger_.Finished(slot);
  }
  return true;
}

Status FeedbackRound::StoreStates(const StateObservations& logged) {
  // the round's states in id order (a logged state that is not one of them is not stored: a
  // ranking naming it is refused as any ranking of states not the round's)
  std::vector<uint64_t> ids;
  for (const auto& [id, frame] : states_.frames()) {
    if (!dataset_->HasState(id)) ids.push_back(id);
  }
  if (ids.empty()) return Status::Ok();
  const int obs_dim = dataset_->obs_dim();
  Eigen::MatrixXd states(obs_dim, static_cast<Eigen::Index>(ids.size()));
  int differ = 0;
  for (size_t k = 0; k < ids.size(); ++k) {
    const std::vector<float>& came = states_.frames().at(ids[k]).state;
    const auto seen = logged.find(ids[k]);
    const std::vector<float>& s = seen != logged.end() ? seen->second : came;
    if (static_cast<int>(s.size()) != obs_dim) {
      return InvalidArgument("round " + std::to_string(round_) + ": the logged state " +
                             std::to_string(ids[k]) + " has " + std::to_string(s.size()) +
                             " values, the env's observations " + std::to_string(obs_dim));
    }
    differ += s != came ? 1 : 0;
    for (int i = 0; i < obs_dim; ++i) states(i, static_cast<Eigen::Index>(k)) = s[i];
  }
  if (differ > 0) {
    std::fprintf(stderr,
                 "learner: round %u: %d of the states the person ranked are not what the actors "
                 "sampled again; the dataset keeps the person's\n",
                 round_, differ);
  }
  return dataset_->AddStates(ids, states);
}

std::string FeedbackRound::Waiting(double now_s) const {
  if (!asked_) return "";
  char out[160];
  const int wanted = options_.config.states_per_round;
  if (complete_at_s_ < 0) {
    std::snprintf(out, sizeof(out), "round %u: %zu of %d states in, asked %.0f s ago", round_,
                  states_.size(), wanted, now_s - asked_at_s_);
  } else {
    std::snprintf(out, sizeof(out),
                  "round %u: its %d states are in; waiting %.0f s for its feedback", round_, wanted,
                  now_s - complete_at_s_);
  }
  return out;
}

RewardAgreement FeedbackRound::Agreement(RewardEnsemble* reward) const {
  const auto& frames = states_.frames();
  const int obs_dim = dataset_->obs_dim();
  nn::MatX<float> batch(obs_dim, static_cast<Eigen::Index>(frames.size()));
  std::vector<double> oracle;
  for (const auto& [id, frame] : frames) {
    const Eigen::Index k = static_cast<Eigen::Index>(oracle.size());
    for (int i = 0; i < obs_dim; ++i) batch(i, k) = frame.state[i];
    oracle.push_back(frame.oracle_reward);
  }
  nn::VecX<float> r;
  reward->Predict(batch, &r);
  std::vector<double> predicted(oracle.size());
  for (size_t k = 0; k < predicted.size(); ++k) predicted[k] = r(static_cast<Eigen::Index>(k));
  return MeasureAgreement(predicted, oracle);
}

StatusOr<std::vector<HumanRanking>> FeedbackRound::LoggedHumanRankings() {
  if (!options_.resume || human_log_checked_) return std::vector<HumanRanking>();
  human_log_checked_ = true;
  const std::string& log = options_.human_log;
  if (log.empty() || !PathExists(log) || dataset_->HasFeedbackFor(round_)) {
    return std::vector<HumanRanking>();
  }
  return LoggedRankingsOf(log, round_);
}

StatusOr<bool> FeedbackRound::TakeFeedback() {
  // the round's states first: the logs read all of them, and the dataset stores all of them
  if (!states_.AllComplete()) return false;
  // a person's ranking the labeler logged but this learner never acknowledged: the first of
  // the round's in the log, with the states the person saw
  CLRVIS_ASSIGN_OR_RETURN(std::vector<HumanRanking> logged, LoggedHumanRankings());
  CLRVIS_RETURN_IF_ERROR(StoreStates(logged.empty() ? StateObservations() : logged[0].states));
  if (dataset_->HasFeedbackFor(round_)) return true;  // acknowledged before a restart
  for (const HumanRanking& h : logged) {
    const Status s = dataset_->AddRanking(h.ranking);
    if (s.ok()) {
      std::printf("learner: round %u: took the person's ranking from %s\n", round_,
                  options_.human_log.c_str());
      return true;
    }
    if (!IsRefusal(s)) return s;
    std::fprintf(stderr, "learner: round %u: a logged ranking refused: %s\n", round_,
                 s.ToString().c_str());
  }
  if (pending_ranking_) {
    const Status s = dataset_->AddRanking(*pending_ranking_);
    pending_ranking_.reset();
    if (s.ok() || s.code() == StatusCode::kAlreadyExists) return true;
    if (!IsRefusal(s)) return s;      // not stored, and the labeler answered: stop, loudly
    ++counters_->malformed_feedback;  // e.g. it names states that are not the round's
    std::fprintf(stderr, "learner: round %u: ranking refused: %s\n", round_, s.ToString().c_str());
  }
  if (pending_comparisons_) {
    const Status s = dataset_->AddComparisons(*pending_comparisons_);
    pending_comparisons_.reset();
    if (s.ok() || s.code() == StatusCode::kAlreadyExists) return true;
    if (!IsRefusal(s)) return s;
    ++counters_->malformed_feedback;
    std::fprintf(stderr, "learner: round %u: comparisons refused: %s\n", round_,
                 s.ToString().c_str());
  }
  return false;
}

}  // namespace clrvis
