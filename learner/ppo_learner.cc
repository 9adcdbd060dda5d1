#include "learner/ppo_learner.h"

#include <cmath>

#include "core/binary_io.h"
#include "learner/ppo_state.h"

namespace clrvis {
namespace {

constexpr uint64_t kMagic = 0x4e524c4f50505643ull;  // "CVPPOLRN"
constexpr uint64_t kFormat = 1;

}  // namespace

PpoLearner::PpoLearner(const PpoLearnerOptions& options, const TaskSpec* spec,
                       nn::Activation activation)
    : options_(options),
      obs_dim_(spec->obs_dim),
      act_dim_(spec->act_dim),
      agent_(spec->obs_dim, spec->act_dim, options.ppo.hidden, activation),
      obs_norm_(spec->obs_dim, options.ppo.clip_obs),
      reward_scaler_(0, options.ppo.gamma, options.ppo.clip_reward),
      rng_(options.seed) {}

StatusOr<std::unique_ptr<PpoLearner>> PpoLearner::Create(const PpoLearnerOptions& options) {
  CLRVIS_RETURN_IF_ERROR(options.ppo.Validate("learner options"));
  CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* spec, FindTask(options.env));
  CLRVIS_ASSIGN_OR_RETURN(nn::Activation activation, nn::ParseActivation(options.ppo.activation));
  const int batch = options.ppo.batch_per_rollout();
  if (options.total_steps < batch) {
    return InvalidArgument("total steps " + std::to_string(options.total_steps) +
                           " is less than one rollout (" + std::to_string(batch) + ")");
  }
  std::unique_ptr<PpoLearner> l(new PpoLearner(options, spec, activation));
  l->batch_ = batch;
  l->num_updates_ = options.total_steps / batch;
  l->params_.resize(l->agent_.NumParams());
  // the same initialisation as PpoTrainer with the same seed
  std::mt19937_64 init_rng(options.seed ^ 0x9e3779b97f4a7c15ull);
  l->agent_.Init(options.ppo.log_std_init, &init_rng, l->params_.data());
  l->updater_ = std::make_unique<PpoUpdater>(&l->agent_, options.ppo, l->num_updates_);
  // one "env" of n_steps = batch: chunk ends are marked as cuts for GAE
  l->buffer_.Resize(batch, 1, spec->obs_dim, spec->act_dim);
  l->raw_obs_.resize(spec->obs_dim, batch);
  l->raw_next_obs_.resize(spec->obs_dim, batch);
  l->stream_of_.assign(batch, 0);
  l->cut_.assign(batch, 0);
  l->restart_.assign(batch, LogRestart::kNone);
  l->oracle_.assign(batch, 0.f);
  l->next_norm_.resize(spec->obs_dim, batch);
  return l;
}

int PpoLearner::Stream(const std::string& actor_id, uint32_t env_index) {
  const std::string key = actor_id + "/" + std::to_string(env_index);
  auto it = streams_.find(key);
  if (it != streams_.end()) return it->second;
  const int slot = static_cast<int>(reward_scaler_.returns().size());
  reward_scaler_.returns().push_back(0.0);
  episodes_.push_back(EpisodeRecord());
  episodes_.back().length = -1;  // not seen from its start yet
  expected_step_.push_back(-1);
  streams_[key] = slot;
  return slot;
}

StatusOr<int> PpoLearner::AddChunk(const RolloutChunk& c) {
  CLRVIS_RETURN_IF_ERROR(c.Validate(obs_dim_, act_dim_));
  const int steps = c.steps;
  const int take = std::min<int>(steps, needed());
  if (take == 0) return 0;
  const int stream = Stream(c.actor_id, c.env_index);
  // an episode is logged only if the learner saw every step of it: a chunk that does not
  // continue where the stream's last one ended restarts the count
  const int64_t first_step = c.episode_step;
  LogRestart restart = LogRestart::kNone;
  if (first_step != expected_step_[stream]) {
    restart = first_step == 0 ? LogRestart::kEpisodeStart : LogRestart::kMidEpisode;
  }
  int64_t step = first_step;
  for (int t = 0; t < take; ++t) {
    step = (c.terminated[t] || c.truncated[t]) ? 0 : step + 1;
  }
  expected_step_[stream] = take == steps ? step : -1;
  for (int t = 0; t < take; ++t) {
    const int i = filled_ + t;
    for (int k = 0; k < obs_dim_; ++k) {
      raw_obs_(k, i) = c.obs[t * obs_dim_ + k];
      raw_next_obs_(k, i) = c.next_obs[t * obs_dim_ + k];
    }
    for (int k = 0; k < act_dim_; ++k) buffer_.actions(k, i) = c.actions[t * act_dim_ + k];
    buffer_.log_probs(i) = c.log_probs[t];
    buffer_.terminated[i] = c.terminated[t] != 0;
    buffer_.truncated[i] = c.truncated[t] != 0;
    stream_of_[i] = stream;
    restart_[i] = t == 0 ? restart : LogRestart::kNone;
    cut_[i] = t + 1 == take;
    oracle_[i] = c.oracle_rewards[t];
  }
  filled_ += take;
  return take;
}

void PpoLearner::DiscardPartial() { filled_ = 0; }

Status PpoLearner::Update(RewardSource* reward, UpdateLog* log) {
  if (!ready()) {
    return FailedPrecondition("the rollout has " + std::to_string(filled_) + " of " +
                              std::to_string(batch_) + " steps");
  }
  if (done()) return FailedPrecondition("all " + std::to_string(num_updates_) + " updates done");
  *log = UpdateLog();
  const PpoConfig& c = options_.ppo;
  // normalise with the statistics the actors acted under
  for (int i = 0; i < batch_; ++i) {
    if (c.normalize_obs) {
      obs_norm_.Normalize(raw_obs_.col(i).data(), buffer_.obs.col(i).data());
      obs_norm_.Normalize(raw_next_obs_.col(i).data(), next_norm_.col(i).data());
    } else {
      buffer_.obs.col(i) = raw_obs_.col(i).cast<float>();
      next_norm_.col(i) = raw_next_obs_.col(i).cast<float>();
    }
  }
  const float* critic = params_.data() + agent_.CriticOffset();
  agent_.critic().Forward(critic, buffer_.obs, &critic_cache_);
  buffer_.values = critic_cache_.z.back().row(0).transpose();
  agent_.critic().Forward(critic, next_norm_, &critic_cache_);
  buffer_.next_values = critic_cache_.z.back().row(0).transpose();
  reward->Rewards(raw_next_obs_, &rewards_);

  // per transition in arrival order (each stream's steps are in order): scale rewards, log
  // episodes, and cut GAE at chunk ends without touching the episode flags it bootstraps by
  std::vector<uint8_t> episode_truncated = buffer_.truncated;
  for (int i = 0; i < batch_; ++i) {
    const int s = stream_of_[i];
    const bool done = buffer_.terminated[i] || buffer_.truncated[i];
    buffer_.rewards(i) = static_cast<float>(
        c.normalize_reward ? reward_scaler_.Scale(s, rewards_(i), done) : rewards_(i));
    EpisodeRecord& ep = episodes_[s];
    if (restart_[i] != LogRestart::kNone) {
      ep = EpisodeRecord();
      ep.length = restart_[i] == LogRestart::kEpisodeStart ? 0 : -1;
    }
    if (ep.length >= 0) {
      ep.oracle_return += oracle_[i];
      ep.train_return += rewards_(i);
      ++ep.length;
    }
    ++global_step_;
    if (done) {
      if (ep.length > 0) {
        ep.global_step = global_step_;
        log->episodes.push_back(ep);
      }
      ep = EpisodeRecord();  // the next step starts an episode, seen from its start
    }
    if (cut_[i] && !buffer_.terminated[i]) buffer_.truncated[i] = 1;
  }
  ComputeGae(c.gamma, c.gae_lambda, &buffer_);
  buffer_.truncated = episode_truncated;
  ++update_;
  log->stats = updater_->Update(update_, buffer_, &rng_, params_.data());
  log->update = update_;
  log->global_step = global_step_;
  // the running statistics take in the rollout; the next weights carry them
  if (c.normalize_obs) {
    for (int i = 0; i < batch_; ++i) obs_norm_.Update(raw_obs_.col(i).data());
  }
  filled_ = 0;
  return Status::Ok();
}

PolicySnapshot PpoLearner::Policy(uint64_t version) const {
  return MakePolicySnapshot(version, options_.env, agent_, options_.ppo, obs_norm_, params_.data());
}

Status PpoLearner::Save(const std::string& path) const {
  BinaryWriter w;
  SaveTo(&w);
  return w.CommitTo(path);
}

Status PpoLearner::Load(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(BinaryReader r, BinaryReader::FromFile(path));
  CLRVIS_RETURN_IF_ERROR(LoadFrom(&r, path));
  if (!r.at_end()) return InvalidArgument("'" + path + "' has trailing bytes");
  return Status::Ok();
}

void PpoLearner::SaveTo(BinaryWriter* out) const {
  BinaryWriter& w = *out;
  w.U64(kMagic);
  w.U64(kFormat);
  w.Str(options_.env);
  w.U64(static_cast<uint64_t>(agent_.NumParams()));
  w.I64(update_);
  w.I64(global_step_);
  PpoState::Write(&w, params_, updater_->adam(), obs_norm_, reward_scaler_);
  std::ostringstream rng;
  rng << rng_;
  w.Str(rng.str());
  w.U64(streams_.size());
  for (const auto& [key, slot] : streams_) {
    w.Str(key);
    w.F64(reward_scaler_.returns()[slot]);
  }
}

Status PpoLearner::LoadFrom(BinaryReader* in, const std::string& path) {
  BinaryReader& r = *in;
  if (r.U64() != kMagic) return InvalidArgument("'" + path + "' is not a learner checkpoint");
  if (r.U64() != kFormat) return InvalidArgument("'" + path + "' has an unsupported format");
  const std::string env = r.Str();
  const uint64_t num_params = r.U64();
  if (!r.status().ok()) return r.status();
  if (env != options_.env || num_params != static_cast<uint64_t>(agent_.NumParams())) {
    return InvalidArgument("'" + path + "' was written for " + env + " with " +
                           std::to_string(num_params) + " parameters; this run has " +
                           options_.env + " and " + std::to_string(agent_.NumParams()));
  }
  // everything into temporaries: a bad file changes nothing
  const int64_t update = r.I64(), global_step = r.I64();
  PpoState state;
  state.Read(&r, static_cast<size_t>(params_.size()), obs_dim_);
  std::istringstream rng_text(r.Str());
  std::mt19937_64 rng;
  if (!(rng_text >> rng)) r.Fail("bad RNG state");
  const uint64_t num_streams = r.U64();
  if (num_streams > 100000) r.Fail("implausible stream count");
  std::map<std::string, int> streams;
  std::vector<double> returns;
  for (uint64_t k = 0; r.status().ok() && k < num_streams; ++k) {
    const std::string key = r.Str();
    streams[key] = static_cast<int>(returns.size());
    returns.push_back(r.F64());
  }
  if (!r.status().ok()) return r.status();
  update_ = update;
  global_step_ = global_step;
  state.Apply(&params_, &updater_->adam(), &obs_norm_, &reward_scaler_);
  reward_scaler_.returns() = returns;
  streams_ = streams;
  episodes_.assign(returns.size(), EpisodeRecord());
  for (auto& ep : episodes_) ep.length = -1;
  expected_step_.assign(returns.size(), -1);
  rng_ = rng;
  filled_ = 0;
  return Status::Ok();
}

}  // namespace clrvis
