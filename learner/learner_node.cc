#include "learner/learner_node.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <thread>

#include "actors/env_spec.h"
#include "core/binary_io.h"
#include "core/dds/feedback_msg.h"
#include "core/dds/node_status.h"
#include "core/files.h"
#include "core/sample_share.h"

namespace clrvis {
namespace {

using Clock = std::chrono::steady_clock;
constexpr uint64_t kMagic = 0x5450434b4e524c43ull;  // "CLRNKCPT"
constexpr uint64_t kFormat = 1;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

bool FileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

bool EmptyOrMissing(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) != 0 || st.st_size == 0;
}

// Keeps the header and the first `rows` rows of a CSV (rows written after the checkpoint a
// resumed run continues from are written again).
Status TruncateCsv(const std::string& path, uint64_t rows) {
  std::ifstream in(path);
  if (!in) return Status::Ok();
  std::string kept, line;
  for (uint64_t n = 0; n <= rows && std::getline(in, line); ++n) kept += line + "\n";
  in.close();
  std::ofstream out(path, std::ios::trunc);
  out << kept;
  if (!out) return IoError("cannot rewrite '" + path + "'");
  return Status::Ok();
}

}  // namespace

LearnerNode::LearnerNode(const LearnerNodeOptions& options) : options_(options) {}

LearnerNode::~LearnerNode() = default;

StatusOr<std::unique_ptr<LearnerNode>> LearnerNode::Create(const LearnerNodeOptions& o) {
  CLRVIS_RETURN_IF_ERROR(o.ppo.Validate("learner options"));
  CLRVIS_RETURN_IF_ERROR(o.reward_model.Validate("learner options"));
  CLRVIS_RETURN_IF_ERROR(o.learner.Validate("learner options"));
  if (o.run_dir.empty()) return InvalidArgument("the learner needs a run directory");
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(o.run_dir));
  CLRVIS_ASSIGN_OR_RETURN(const EnvSpec* spec, FindEnvSpec(o.env));
  std::unique_ptr<LearnerNode> node(new LearnerNode(o));
  PpoLearnerOptions po;
  po.env = o.env;
  po.seed = o.seed;
  po.ppo = o.ppo;
  po.total_steps = o.learner.total_steps();
  CLRVIS_ASSIGN_OR_RETURN(node->ppo_, PpoLearner::Create(po));
  node->reward_model_ =
      std::make_unique<RewardModel>(spec->obs_dim, o.reward_model, o.seed ^ 0x7265776172640000ull);
  CLRVIS_ASSIGN_OR_RETURN(node->dataset_,
                          ComparisonDataset::Open(node->Path("comparisons.log"), spec->obs_dim));
  const bool has_checkpoint = FileExists(node->Path("learner.ckpt"));
  if (!o.resume && (has_checkpoint || node->dataset_->num_states() > 0)) {
    return AlreadyExists("'" + o.run_dir + "' already holds a run: resume it or use a new one");
  }
  node->fitter_ = std::make_unique<RewardFitter>(node->reward_model_.get(), node->dataset_.get(),
                                                 o.reward_model.batch_size, o.seed ^ 0xf17ull);
  node->reward_source_ = std::make_unique<RewardModelSource>(node->reward_model_.get());
  if (o.resume && has_checkpoint) CLRVIS_RETURN_IF_ERROR(node->Restore());
  CLRVIS_RETURN_IF_ERROR(TruncateCsv(node->Path("curve.csv"), node->curve_rows_));
  CLRVIS_RETURN_IF_ERROR(TruncateCsv(node->Path("metrics.csv"), node->metrics_rows_));
  // the headers, unless the files have them (a run resumed from a checkpoint of row 0 does)
  const bool curve_header = EmptyOrMissing(node->Path("curve.csv"));
  const bool metrics_header = EmptyOrMissing(node->Path("metrics.csv"));
  node->curve_.open(node->Path("curve.csv"), std::ios::app);
  node->metrics_.open(node->Path("metrics.csv"), std::ios::app);
  if (!node->curve_ || !node->metrics_) {
    return IoError("cannot write the logs in '" + o.run_dir + "'");
  }
  if (curve_header) {
    node->curve_ << "update,env_steps,round,episodes,oracle_return,learned_return,pg_loss,"
                    "v_loss,entropy,approx_kl,clip_fraction,explained_variance,wall_s\n";
  }
  if (metrics_header) {
    node->metrics_ << "round,human_seconds,env_steps,oracle_return,episodes,wall_s,rankings,"
                      "comparison_sets,states,agreement,agreement_top,heldout_agreement,"
                      "heldout_agreement_top\n";
  }

  CLRVIS_ASSIGN_OR_RETURN(node->participant_, dds::Participant::Create(o.dds));
  auto* p = node->participant_.get();
  CLRVIS_ASSIGN_OR_RETURN(node->weights_, dds::Writer<msg::PolicyWeights>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->reward_weights_, dds::Writer<msg::RewardModelWeights>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->requests_, dds::Writer<msg::SampleRequest>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->status_, dds::Writer<msg::NodeStatus>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->chunks_, dds::Reader<msg::RolloutChunk>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->frames_, dds::Reader<msg::LabelFrame>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->rankings_, dds::Reader<msg::ClusterRanking>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->comparisons_, dds::Reader<msg::Comparisons>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->statuses_, dds::Reader<msg::NodeStatus>::Create(p));
  LearnerNode* self = node.get();
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::RolloutChunk>(
      node->chunks_.get(), [self](const msg::RolloutChunk& c) { self->OnChunk(c); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::LabelFrame>(
      node->frames_.get(), [self](const msg::LabelFrame& f) { self->OnFrame(f); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::ClusterRanking>(
      node->rankings_.get(), [self](const msg::ClusterRanking& r) { self->OnRanking(r); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::Comparisons>(
      node->comparisons_.get(), [self](const msg::Comparisons& c) { self->OnComparisons(c); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::NodeStatus>(
      node->statuses_.get(), [self](const msg::NodeStatus& s) { self->OnStatus(s); }));
  node->started_ = node->last_progress_ = Clock::now();
  return node;
}

double LearnerNode::MeanRecentReturn() const {
  if (recent_returns_.empty()) return NAN;
  return std::accumulate(recent_returns_.begin(), recent_returns_.end(), 0.0) /
         static_cast<double>(recent_returns_.size());
}

double LearnerNode::WallSeconds() const { return wall_before_ + Seconds(Clock::now() - started_); }

// --- samples ----------------------------------------------------------------------------------

void LearnerNode::OnChunk(const msg::RolloutChunk& c) {
  if (phase_ == Phase::kDone) return;
  if (c.policy_version() < accept_from_version_) {
    ++counters_.stale_chunks;  // made by parameters PPO has moved on from
    return;
  }
  if (c.policy_version() > weights_version_) {
    ++counters_.malformed_chunks;  // weights this learner never published
    return;
  }
  auto took = ppo_->AddChunk(c);
  if (!took.ok()) {
    if (++counters_.malformed_chunks <= 5) {
      std::fprintf(stderr, "learner: dropped a chunk: %s\n", took.status().ToString().c_str());
    }
    return;
  }
  ++counters_.chunks;
  if (*took > 0) last_progress_ = Clock::now();
}

void LearnerNode::OnFrame(const msg::LabelFrame& f) {
  // the state vector is what is learnt from; the frame's oracle reward is for the simulated
  // labelers and, here, only for the reward model's agreement in metrics.csv
  if (phase_ != Phase::kFeedback || f.iteration() != static_cast<uint32_t>(round_)) {
    ++counters_.stale_frames;
    return;
  }
  const auto& s = f.state();
  if (s.size() != static_cast<size_t>(ppo_->obs_dim()) ||
      !std::all_of(s.begin(), s.end(), [](float x) { return std::isfinite(x); })) {
    ++counters_.malformed_frames;
    return;
  }
  round_states_[f.state_id()] = RoundFrame{s, f.oracle_reward(), f.actor_id()};
  ++counters_.frames;
}

void LearnerNode::OnRanking(const msg::ClusterRanking& m) {
  auto r = FromMessage(m);
  if (!r.ok()) {
    ++counters_.malformed_feedback;
    std::fprintf(stderr, "learner: dropped a ranking: %s\n", r.status().ToString().c_str());
    return;
  }
  if (phase_ != Phase::kFeedback || r->iteration != static_cast<uint32_t>(round_)) {
    ++counters_.stale_feedback;
    return;
  }
  pending_ranking_ = std::move(*r);
}

void LearnerNode::OnComparisons(const msg::Comparisons& m) {
  auto c = FromMessage(m);
  if (!c.ok()) {
    ++counters_.malformed_feedback;
    std::fprintf(stderr, "learner: dropped comparisons: %s\n", c.status().ToString().c_str());
    return;
  }
  if (phase_ != Phase::kFeedback || c->iteration != static_cast<uint32_t>(round_)) {
    ++counters_.stale_feedback;
    return;
  }
  pending_comparisons_ = std::move(*c);
}

void LearnerNode::OnStatus(const msg::NodeStatus& s) {
  if (s.role() != "actor" || s.node_id().empty() || s.node_id().size() > 128) return;
  Actor& a = actors_[s.node_id()];
  a.last_seen = Clock::now();
  if (auto envs = dds::CounterValue(s, "envs")) {
    a.envs = static_cast<int>(std::clamp<uint64_t>(*envs, 1, 256));
  }
}

std::vector<std::string> LearnerNode::LiveActors(int* envs) const {
  std::vector<std::string> live;
  *envs = 0;
  const auto now = Clock::now();
  for (const auto& [id, a] : actors_) {
    if (Seconds(now - a.last_seen) <= options_.learner.actor_timeout_s) {
      live.push_back(id);
      *envs += a.envs;
    }
  }
  return live;
}

// --- the loop ---------------------------------------------------------------------------------

Status LearnerNode::PublishWeights(bool with_rollout) {
  int envs = 0;
  LiveActors(&envs);
  uint32_t steps = 0;
  if (with_rollout) {
    if (envs == 0) {
      last_progress_ = Clock::now();  // no actor yet: ask again after the rollout timeout
      return Status::Ok();
    }
    steps = static_cast<uint32_t>((ppo_->needed() + envs - 1) / envs);
  }
  msg::PolicyWeights m = ToMessage(ppo_->Policy(++weights_version_));
  m.rollout_steps(steps);
  if (ppo_->update() != published_update_) {
    accept_from_version_ = weights_version_;  // new parameters: older chunks are stale now
    published_update_ = ppo_->update();
  }
  CLRVIS_RETURN_IF_ERROR(weights_->Write(m));
  last_progress_ = Clock::now();
  return Status::Ok();
}

Status LearnerNode::StartRound() {
  int envs = 0;
  const std::vector<std::string> live = LiveActors(&envs);
  if (live.empty()) return Status::Ok();  // wait for an actor
  CLRVIS_RETURN_IF_ERROR(PublishWeights(false));
  asked_.clear();
  unasked_ = 0;
  round_requests_ = 0;
  // above every id the dataset holds, so a round asked again after a crash cannot reuse one
  const uint64_t block = uint64_t{1} << 32;
  const uint64_t first_id = std::max<uint64_t>(static_cast<uint64_t>(round_) << 40,
                                               (dataset_->MaxStateId() / block + 1) * block);
  CLRVIS_RETURN_IF_ERROR(AskForStates(live, options_.learner.states_per_round, first_id));
  round_requested_ = true;
  std::printf("learner: round %d: asked %zu actor(s) for %d states of policy %llu\n", round_,
              live.size(), options_.learner.states_per_round,
              static_cast<unsigned long long>(weights_version_));
  std::fflush(stdout);
  return Status::Ok();
}

Status LearnerNode::AskForStates(const std::vector<std::string>& actors, int wanted,
                                 uint64_t first_id) {
  msg::SampleRequest r;
  r.iteration(static_cast<uint32_t>(round_));
  r.states_wanted(static_cast<uint32_t>(wanted));
  r.policy_version(weights_version_);
  r.seed(options_.seed * 1000003 + static_cast<uint64_t>(round_) +
         static_cast<uint64_t>(round_requests_) * 7777);
  r.mixed_policy(options_.learner.mixed_policy);
  r.states_per_episode(static_cast<uint32_t>(options_.learner.states_per_episode));
  r.actor_ids(actors);
  r.frame_readers(static_cast<uint32_t>(options_.learner.frame_readers));
  r.first_state_id(first_id);
  CLRVIS_RETURN_IF_ERROR(requests_->Write(r));
  const int n = static_cast<int>(actors.size());
  for (int k = 0; k < n; ++k) asked_[actors[k]] += SampleShare(wanted, n, k);
  round_first_id_ = first_id;
  ++round_requests_;
  return Status::Ok();
}

Status LearnerNode::ReaskLostActors() {
  const auto now = Clock::now();
  if (now - last_reask_check_ < std::chrono::seconds(1)) return Status::Ok();
  last_reask_check_ = now;
  if (pending_ranking_ || pending_comparisons_ ||
      round_states_.size() >= static_cast<size_t>(options_.learner.states_per_round)) {
    return Status::Ok();  // the states came (the feedback too)
  }
  std::map<std::string, int> received;
  for (const auto& [id, frame] : round_states_) ++received[frame.actor];
  int envs = 0;
  const std::vector<std::string> live = LiveActors(&envs);
  for (auto& [actor, share] : asked_) {
    const int got = received[actor];
    if (got >= share || std::find(live.begin(), live.end(), actor) != live.end()) continue;
    std::printf("learner: round %d: %s went quiet after %d of its %d states\n", round_,
                actor.c_str(), got, share);
    unasked_ += share - got;
    share = got;
  }
  if (unasked_ == 0 || live.empty()) return Status::Ok();  // no one to ask yet
  const int wanted = unasked_;
  unasked_ = 0;
  CLRVIS_RETURN_IF_ERROR(AskForStates(live, wanted, round_first_id_ + (uint64_t{1} << 32)));
  std::printf("learner: round %d: asked %zu actor(s) for the %d states owed\n", round_, live.size(),
              wanted);
  std::fflush(stdout);
  return Status::Ok();
}

Status LearnerNode::StoreRoundStates() {
  std::vector<uint64_t> ids;
  for (const auto& [id, frame] : round_states_) {
    if (!dataset_->HasState(id)) ids.push_back(id);
  }
  if (ids.empty()) return Status::Ok();
  Eigen::MatrixXd states(ppo_->obs_dim(), static_cast<Eigen::Index>(ids.size()));
  for (size_t k = 0; k < ids.size(); ++k) {
    const auto& s = round_states_.at(ids[k]).state;
    for (int i = 0; i < ppo_->obs_dim(); ++i) states(i, static_cast<Eigen::Index>(k)) = s[i];
  }
  return dataset_->AddStates(ids, states);
}

StatusOr<bool> LearnerNode::TakeFeedback() {
  const uint32_t round = static_cast<uint32_t>(round_);
  if (dataset_->HasFeedbackFor(round)) return true;  // acknowledged before a restart
  if (options_.resume && !human_log_checked_) {
    human_log_checked_ = true;
    // a person's ranking the labeler logged but this learner never acknowledged
    std::ifstream in(options_.human_log);
    std::string line;
    while (std::getline(in, line)) {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object() || j.value("iteration", -1) != round_) continue;
      ClusterRanking r;
      r.iteration = round;
      r.labeler_id = j.value("labeler_id", std::string("human"));
      r.labeler_kind = "human";
      r.human_seconds = j.value("human_seconds", 0.0);
      try {
        r.clusters = j.at("clusters").get<std::vector<std::vector<uint64_t>>>();
      } catch (const nlohmann::json::exception&) {
        continue;
      }
      if (dataset_->AddRanking(r).ok()) {
        std::printf("learner: round %d: took the person's ranking from %s\n", round_,
                    options_.human_log.c_str());
        return true;
      }
    }
  }
  auto missing = [this](const std::vector<uint64_t>& ids) {
    return std::any_of(ids.begin(), ids.end(), [this](uint64_t id) {
      return !dataset_->HasState(id) && round_states_.count(id) == 0;
    });
  };
  if (pending_ranking_) {
    for (const auto& cluster : pending_ranking_->clusters) {
      if (missing(cluster)) return false;  // its frames are still on the way
    }
    CLRVIS_RETURN_IF_ERROR(StoreRoundStates());
    Status s = dataset_->AddRanking(*pending_ranking_);
    pending_ranking_.reset();
    if (s.ok() || s.code() == StatusCode::kAlreadyExists) return true;
    ++counters_.malformed_feedback;
    std::fprintf(stderr, "learner: round %d: ranking refused: %s\n", round_, s.ToString().c_str());
  }
  if (pending_comparisons_) {
    std::vector<uint64_t> ids;
    for (const auto& p : pending_comparisons_->pairs) {
      ids.push_back(p.first);
      ids.push_back(p.second);
    }
    if (missing(ids)) return false;
    CLRVIS_RETURN_IF_ERROR(StoreRoundStates());
    Status s = dataset_->AddComparisons(*pending_comparisons_);
    pending_comparisons_.reset();
    if (s.ok() || s.code() == StatusCode::kAlreadyExists) return true;
    ++counters_.malformed_feedback;
    std::fprintf(stderr, "learner: round %d: comparisons refused: %s\n", round_,
                 s.ToString().c_str());
  }
  return false;
}

RewardAgreement LearnerNode::MeasureRoundAgreement() {
  std::vector<double> oracle;
  std::vector<const std::vector<float>*> states;
  for (const auto& [id, frame] : round_states_) {
    states.push_back(&frame.state);
    oracle.push_back(frame.oracle_reward);
  }
  nn::MatX<float> batch(ppo_->obs_dim(), static_cast<Eigen::Index>(states.size()));
  for (size_t k = 0; k < states.size(); ++k) {
    for (int i = 0; i < ppo_->obs_dim(); ++i)
      batch(i, static_cast<Eigen::Index>(k)) = (*states[k])[i];
  }
  nn::VecX<float> r;
  reward_model_->Predict(batch, &r);
  std::vector<double> predicted(states.size());
  for (size_t k = 0; k < states.size(); ++k) predicted[k] = r(static_cast<Eigen::Index>(k));
  return MeasureAgreement(predicted, oracle);
}

Status LearnerNode::FitAndBroadcast() {
  const auto start = Clock::now();
  // before the fit: the last round's model on states it has not seen (after the first round)
  heldout_agreement_ = fitter_->fitted_once() ? MeasureRoundAgreement() : RewardAgreement{};
  const int steps = fitter_->fitted_once() ? options_.reward_model.steps_per_iteration
                                           : options_.reward_model.initial_steps;
  CLRVIS_ASSIGN_OR_RETURN(FitStats fit, fitter_->Fit(steps));
  CLRVIS_RETURN_IF_ERROR(
      reward_weights_->Write(reward_model_->ToMessage(++reward_version_, round_)));
  fit_agreement_ = MeasureRoundAgreement();
  std::printf(
      "learner: round %d: reward model fitted (%d steps, loss %.4f -> %.4f, %.3g implied "
      "comparisons, %.1f s); orders %.3f of the round's state pairs as the oracle does "
      "(%.3f in the top quarter; %.3f and %.3f before the fit); human seconds so far "
      "%.1f\n",
      round_, fit.steps, fit.first_loss, fit.last_loss, fit.implied_comparisons,
      Seconds(Clock::now() - start), fit_agreement_.all, fit_agreement_.top_quarter,
      heldout_agreement_.all, heldout_agreement_.top_quarter, dataset_->human_seconds());
  std::fflush(stdout);
  return Status::Ok();
}

Status LearnerNode::Train() {
  UpdateLog log;
  CLRVIS_RETURN_IF_ERROR(ppo_->Update(reward_source_.get(), &log));
  steps_in_phase_ += ppo_->batch();
  double oracle = 0, learned = 0;
  for (const EpisodeRecord& e : log.episodes) {
    oracle += e.oracle_return;
    learned += e.train_return;
    recent_returns_.push_back(e.oracle_return);
    if (recent_returns_.size() > static_cast<size_t>(options_.learner.eval_episodes)) {
      recent_returns_.pop_front();
    }
  }
  const size_t n = log.episodes.size();
  const UpdateStats& st = log.stats;
  char row[512];
  std::snprintf(row, sizeof(row), "%lld,%lld,%d,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.2f\n",
                static_cast<long long>(log.update), static_cast<long long>(log.global_step), round_,
                n, n ? oracle / n : NAN, n ? learned / n : NAN, st.pg_loss, st.v_loss, st.entropy,
                st.approx_kl, st.clip_fraction, st.explained_variance, WallSeconds());
  curve_ << row;
  ++curve_rows_;
  if (ppo_->done() || steps_in_phase_ >= options_.learner.feedback_interval) return EndPhase();
  if (ppo_->update() % options_.learner.checkpoint_every_updates == 0) {
    CLRVIS_RETURN_IF_ERROR(Checkpoint());
  }
  return PublishWeights(true);
}

void LearnerNode::LogMetrics() {
  const double mean = MeanRecentReturn();
  char row[512];
  std::snprintf(row, sizeof(row), "%d,%.3f,%lld,%.6g,%zu,%.2f,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f\n",
                round_, dataset_->human_seconds(), static_cast<long long>(ppo_->global_step()),
                mean, recent_returns_.size(), WallSeconds(), dataset_->rankings().size(),
                dataset_->comparison_sets().size(), dataset_->num_states(), fit_agreement_.all,
                fit_agreement_.top_quarter, heldout_agreement_.all, heldout_agreement_.top_quarter);
  metrics_ << row;
  metrics_.flush();
  ++metrics_rows_;
  std::printf(
      "learner: round %d done: %lld env steps, %.1f human seconds, oracle return %.3f "
      "(mean of the last %zu episodes), %.0f s\n",
      round_, static_cast<long long>(ppo_->global_step()), dataset_->human_seconds(), mean,
      recent_returns_.size(), WallSeconds());
  std::fflush(stdout);
}

Status LearnerNode::EndPhase() {
  LogMetrics();
  round_states_.clear();  // in the dataset with the feedback (frames that came before the
                          // round's request, as in a replay, were kept)
  if (round_ + 1 < options_.learner.rounds && !ppo_->done()) {
    ++round_;
    phase_ = Phase::kFeedback;
    round_requested_ = false;
    steps_in_phase_ = 0;
  } else {
    phase_ = Phase::kDone;
  }
  CLRVIS_RETURN_IF_ERROR(Checkpoint());
  if (phase_ == Phase::kDone) {
    CLRVIS_RETURN_IF_ERROR(PublishWeights(false));  // the final policy, actors hold still
    std::printf("learner: run finished after %d rounds, %lld env steps, %.1f human seconds\n",
                round_ + 1, static_cast<long long>(ppo_->global_step()), dataset_->human_seconds());
    std::fflush(stdout);
  }
  return Status::Ok();
}

Status LearnerNode::Tick() {
  const auto now = Clock::now();
  if (now - last_status_ >= std::chrono::seconds(1)) PublishStatus();
  switch (phase_) {
    case Phase::kFeedback: {
      CLRVIS_ASSIGN_OR_RETURN(bool have, TakeFeedback());
      if (have) {
        CLRVIS_RETURN_IF_ERROR(FitAndBroadcast());
        phase_ = Phase::kTraining;
        steps_in_phase_ = 0;
        CLRVIS_RETURN_IF_ERROR(Checkpoint());
        // the fit took seconds: take the actors' statuses that came meanwhile before splitting
        // the rollout among the live ones
        loop_.Poll();
        return PublishWeights(true);
      }
      if (!round_requested_) return StartRound();
      return ReaskLostActors();
    }
    case Phase::kTraining:
      if (ppo_->ready()) return Train();
      if (Seconds(now - last_progress_) > options_.learner.rollout_timeout_s) {
        ++counters_.republished;  // an actor went quiet: split what is missing anew
        return PublishWeights(true);
      }
      return Status::Ok();
    case Phase::kDone:
      return Status::Ok();
  }
  return Status::Ok();
}

Status LearnerNode::Run(const std::atomic<bool>* stop_flag) {
  if (reward_version_ > 0) {  // resumed: the embedder needs the reward model it had
    CLRVIS_RETURN_IF_ERROR(
        reward_weights_->Write(reward_model_->ToMessage(reward_version_, round_)));
  }
  if (phase_ == Phase::kTraining) CLRVIS_RETURN_IF_ERROR(PublishWeights(true));
  Status error;
  CLRVIS_RETURN_IF_ERROR(loop_.Run(
      std::chrono::milliseconds(20),
      [this, &error] {
        error = Tick();
        if (!error.ok() || phase_ == Phase::kDone) loop_.Stop();
      },
      stop_flag));
  PublishStatus();
  if (phase_ == Phase::kDone) {
    // best effort, so say it a few times: actors on other hosts stop when they hear it
    for (int k = 0; k < 3; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      PublishStatus();
    }
  }
  if (!error.ok()) return error;
  if (phase_ != Phase::kDone) CLRVIS_RETURN_IF_ERROR(Checkpoint());  // stopped: keep the place
  return Status::Ok();
}

void LearnerNode::PublishStatus() {
  int envs = 0;
  const size_t live = LiveActors(&envs).size();
  const char* phase = phase_ == Phase::kFeedback   ? "feedback"
                      : phase_ == Phase::kTraining ? "training"
                                                   : "done";
  const double mean = MeanRecentReturn();
  char detail[256];
  std::snprintf(detail, sizeof(detail), "phase=%s rounds=%d oracle_return=%.4g human_s=%.1f", phase,
                options_.learner.rounds, mean, dataset_->human_seconds());
  msg::NodeStatus s;
  s.role("learner");
  s.node_id("learner");
  s.iteration(static_cast<uint32_t>(round_));
  s.health(phase_ == Phase::kDone ? msg::Health::HEALTH_STOPPING : msg::Health::HEALTH_OK);
  s.detail(detail);
  s.counters(
      {dds::MakeCounter("env_steps", static_cast<uint64_t>(ppo_->global_step())),
       dds::MakeCounter("total_steps", static_cast<uint64_t>(options_.learner.total_steps())),
       dds::MakeCounter("updates", static_cast<uint64_t>(ppo_->update())),
       dds::MakeCounter("live_actors", live), dds::MakeCounter("chunks", counters_.chunks),
       dds::MakeCounter("stale_chunks", counters_.stale_chunks),
       dds::MakeCounter("malformed_chunks", counters_.malformed_chunks),
       dds::MakeCounter("frames", counters_.frames),
       dds::MakeCounter("stale_frames", counters_.stale_frames),
       dds::MakeCounter("malformed_frames", counters_.malformed_frames),
       dds::MakeCounter("stale_feedback", counters_.stale_feedback),
       dds::MakeCounter("malformed_feedback", counters_.malformed_feedback),
       dds::MakeCounter("republished", counters_.republished),
       dds::MakeCounter("human_ms",
                        static_cast<uint64_t>(std::llround(dataset_->human_seconds() * 1000)))});
  (void)status_->Write(s);  // best effort
  last_status_ = Clock::now();
}

// --- checkpoints ------------------------------------------------------------------------------

Status LearnerNode::Checkpoint() {
  curve_.flush();
  metrics_.flush();
  BinaryWriter w;
  w.U64(kMagic);
  w.U64(kFormat);
  ppo_->SaveTo(&w);
  RewardModel& m = *reward_model_;
  w.F32Vec(m.params());
  w.F32Vec(m.adam().m());
  w.F32Vec(m.adam().v());
  w.I64(m.adam().step());
  w.F64Vec(m.input_mean());
  w.F64Vec(m.input_std());
  w.U64(fitter_->fitted_once() ? 1 : 0);
  std::ostringstream rng;
  rng << fitter_->rng();
  w.Str(rng.str());
  w.U64(static_cast<uint64_t>(phase_));
  w.I64(round_);
  w.I64(steps_in_phase_);
  w.U64(weights_version_);
  w.U64(reward_version_);
  w.F64(WallSeconds());
  w.F64s(std::vector<double>(recent_returns_.begin(), recent_returns_.end()).data(),
         recent_returns_.size());
  w.U64(curve_rows_);
  w.U64(metrics_rows_);
  return w.CommitTo(Path("learner.ckpt"));
}

Status LearnerNode::Restore() {
  const std::string path = Path("learner.ckpt");
  CLRVIS_ASSIGN_OR_RETURN(BinaryReader r, BinaryReader::FromFile(path));
  if (r.U64() != kMagic || r.U64() != kFormat) {
    return InvalidArgument("'" + path + "' is not a learner checkpoint of this version");
  }
  CLRVIS_RETURN_IF_ERROR(ppo_->LoadFrom(&r, path));
  RewardModel& m = *reward_model_;
  msg::RewardModelWeights weights = m.ToMessage(0, 0);
  weights.params(r.F32s());
  nn::VecX<float> am(m.adam().m().size()), av(m.adam().v().size());
  r.F32sInto(am.data(), am.size(), "reward model Adam first moments");
  r.F32sInto(av.data(), av.size(), "reward model Adam second moments");
  const int64_t adam_step = r.I64();
  weights.input_mean(r.F64s());
  weights.input_std(r.F64s());
  const bool fitted = r.U64() != 0;
  std::istringstream rng_text(r.Str());
  std::mt19937_64 rng;
  if (!(rng_text >> rng)) r.Fail("bad reward fitter RNG state");
  const uint64_t phase = r.U64();
  const int64_t round = r.I64(), steps_in_phase = r.I64();
  const uint64_t weights_version = r.U64(), reward_version = r.U64();
  const double wall = r.F64();
  const std::vector<double> recent = r.F64s();
  const uint64_t curve_rows = r.U64(), metrics_rows = r.U64();
  if (!r.status().ok()) return r.status();
  if (!r.at_end()) return InvalidArgument("'" + path + "' has trailing bytes");
  if (phase > 2 || round < 0 || round >= options_.learner.rounds) {
    return InvalidArgument("'" + path + "' is at round " + std::to_string(round) +
                           " of a run with " + std::to_string(options_.learner.rounds));
  }
  CLRVIS_RETURN_IF_ERROR(m.FromMessage(weights));
  m.adam().m() = am;
  m.adam().v() = av;
  m.adam().step() = adam_step;
  fitter_->set_fitted_once(fitted);
  fitter_->rng() = rng;
  phase_ = static_cast<Phase>(phase);
  round_ = static_cast<int>(round);
  steps_in_phase_ = steps_in_phase;
  weights_version_ = weights_version;
  reward_version_ = reward_version;
  wall_before_ = wall;
  recent_returns_.assign(recent.begin(), recent.end());
  curve_rows_ = curve_rows;
  metrics_rows_ = metrics_rows;
  std::printf("learner: resumed %s at round %d (%s), %lld env steps, %.1f human seconds\n",
              options_.run_dir.c_str(), round_,
              phase_ == Phase::kTraining ? "training" : "feedback",
              static_cast<long long>(ppo_->global_step()), dataset_->human_seconds());
  std::fflush(stdout);
  return Status::Ok();
}

}  // namespace clrvis
