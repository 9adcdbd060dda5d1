#include "learner/ppo_trainer.h"

#include <chrono>

#include "core/binary_io.h"
#include "learner/ppo_state.h"

namespace clrvis {
namespace {

constexpr uint64_t kCheckpointMagic = 0x4b43505349565243ull;  // "CRVISPCK"
constexpr uint64_t kCheckpointVersion = 1;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string RngText(const std::mt19937_64& rng) {
  std::ostringstream out;
  out << rng;
  return out.str();
}

}  // namespace

PpoTrainer::PpoTrainer(const TrainerOptions& options, const EnvironmentFactory& make_env,
                       RewardSource* reward, const TaskSpec* spec, nn::Activation activation)
    : options_(options),
      make_env_(make_env),
      reward_(reward),
      spec_(spec),
      agent_(spec->obs_dim, spec->act_dim, options.ppo.hidden, activation),
      obs_norm_(spec->obs_dim, options.ppo.clip_obs),
      reward_scaler_(options.ppo.n_envs, options.ppo.gamma, options.ppo.clip_reward),
      rng_(options.seed) {}

StatusOr<std::unique_ptr<PpoTrainer>> PpoTrainer::Create(const TrainerOptions& options,
                                                         const EnvironmentFactory& make_env,
                                                         RewardSource* reward) {
  CLRVIS_RETURN_IF_ERROR(options.ppo.Validate("trainer options"));
  CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* spec, FindTask(options.env));
  CLRVIS_ASSIGN_OR_RETURN(nn::Activation activation, nn::ParseActivation(options.ppo.activation));
  if (options.total_steps < options.ppo.batch_per_rollout()) {
    return InvalidArgument("total steps " + std::to_string(options.total_steps) +
                           " is less than one rollout (" +
                           std::to_string(options.ppo.batch_per_rollout()) + ")");
  }
  std::unique_ptr<PpoTrainer> t(new PpoTrainer(options, make_env, reward, spec, activation));
  const PpoConfig& c = options.ppo;
  t->num_updates_ = options.total_steps / c.batch_per_rollout();
  t->params_.resize(t->agent_.NumParams());
  std::mt19937_64 init_rng(options.seed ^ 0x9e3779b97f4a7c15ull);
  t->agent_.Init(c.log_std_init, &init_rng, t->params_.data());
  t->updater_ = std::make_unique<PpoUpdater>(&t->agent_, c, t->num_updates_);
  t->buffer_.Resize(c.n_steps, c.n_envs, spec->obs_dim, spec->act_dim);
  t->current_obs_.resize(spec->obs_dim, c.n_envs);
  t->final_obs_.resize(spec->obs_dim, 1);
  t->next_raw_.resize(spec->obs_dim, c.n_envs);
  t->action_.resize(spec->act_dim);
  t->episode_oracle_.assign(c.n_envs, 0.0);
  t->episode_train_.assign(c.n_envs, 0.0);
  t->episode_length_.assign(c.n_envs, 0);
  for (int e = 0; e < c.n_envs; ++e) {
    CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<Environment> env, make_env());
    if (env->task().name != spec->name) {
      return InvalidArgument("the environment factory makes " + env->task().name + ", not " +
                             spec->name);
    }
    CLRVIS_RETURN_IF_ERROR(env->Reset(options.seed + static_cast<uint64_t>(e)));
    t->Observe(env->obs(), true, &t->current_obs_, e);
    t->envs_.push_back(std::move(env));
  }
  return t;
}

void PpoTrainer::Observe(const double* raw, bool learn, nn::MatX<float>* out, int col) {
  if (!options_.ppo.normalize_obs) {
    for (int i = 0; i < spec_->obs_dim; ++i) (*out)(i, col) = static_cast<float>(raw[i]);
    return;
  }
  if (learn) obs_norm_.Update(raw);
  obs_norm_.Normalize(raw, out->col(col).data());
}

void PpoTrainer::Values(const nn::MatX<float>& obs, nn::VecX<float>* values) {
  agent_.critic().Forward(params_.data() + agent_.CriticOffset(), obs, &critic_cache_);
  *values = critic_cache_.z.back().row(0).transpose();
}

Status PpoTrainer::Collect(UpdateLog* log) {
  const PpoConfig& c = options_.ppo;
  const int n = c.n_envs;
  const auto log_std = agent_.LogStd(params_.data());
  for (int t = 0; t < c.n_steps; ++t) {
    // act on the current observations of all envs at once
    agent_.actor().Forward(params_.data(), current_obs_, &actor_cache_);
    nn::GaussianSample<float>(actor_cache_.z.back(), log_std, &rng_, &actions_);
    nn::GaussianLogProb<float>(actor_cache_.z.back(), log_std, actions_, &logp_);
    Values(current_obs_, &values_);
    const int base = t * n;
    buffer_.obs.middleCols(base, n) = current_obs_;
    buffer_.actions.middleCols(base, n) = actions_;
    buffer_.log_probs.segment(base, n) = logp_;
    buffer_.values.segment(base, n) = values_;

    for (int e = 0; e < n; ++e) {
      for (int j = 0; j < spec_->act_dim; ++j) action_[j] = actions_(j, e);
      StepResult r;
      CLRVIS_RETURN_IF_ERROR(envs_[e]->Step(action_.data(), &r));
      next_raw_.col(e) = Eigen::Map<const Eigen::VectorXd>(envs_[e]->obs(), spec_->obs_dim);
      buffer_.terminated[base + e] = r.terminated ? 1 : 0;
      buffer_.truncated[base + e] = r.truncated ? 1 : 0;
      episode_oracle_[e] += r.oracle_reward;
      ++episode_length_[e];
    }
    reward_->Rewards(next_raw_, &rewards_);
    global_step_ += n;
    for (int e = 0; e < n; ++e) {
      const int i = base + e;
      const bool done = buffer_.terminated[i] || buffer_.truncated[i];
      episode_train_[e] += rewards_(e);
      buffer_.rewards(i) = static_cast<float>(
          c.normalize_reward ? reward_scaler_.Scale(e, rewards_(e), done) : rewards_(e));
      if (buffer_.truncated[i] && !buffer_.terminated[i]) {
        // cut by the time limit: bootstrap from the value of the final observation
        Observe(next_raw_.col(e).data(), false, &final_obs_, 0);
        Values(final_obs_, &final_value_);
        buffer_.next_values(i) = final_value_(0);
      }
      if (done) {
        log->episodes.push_back(
            {global_step_, episode_oracle_[e], episode_train_[e], episode_length_[e]});
        episode_oracle_[e] = episode_train_[e] = 0.0;
        episode_length_[e] = 0;
        CLRVIS_RETURN_IF_ERROR(envs_[e]->Reset());
        Observe(envs_[e]->obs(), true, &current_obs_, e);
      } else {
        Observe(next_raw_.col(e).data(), true, &current_obs_, e);
      }
    }
  }
  // V(s') inside episodes is the next step's value; after the last step, of the current obs
  Values(current_obs_, &values_);
  for (int t = 0; t < c.n_steps; ++t) {
    for (int e = 0; e < n; ++e) {
      const int i = t * n + e;
      if (buffer_.terminated[i] || buffer_.truncated[i]) continue;
      buffer_.next_values(i) = t + 1 < c.n_steps ? buffer_.values(i + n) : values_(e);
    }
  }
  return Status::Ok();
}

Status PpoTrainer::Iterate(UpdateLog* log) {
  if (done()) return FailedPrecondition("all " + std::to_string(num_updates_) + " updates done");
  *log = UpdateLog();
  log->episodes.reserve(static_cast<size_t>(options_.ppo.batch_per_rollout()));
  const auto start = std::chrono::steady_clock::now();
  CLRVIS_RETURN_IF_ERROR(Collect(log));
  log->collect_seconds = SecondsSince(start);
  const auto update_start = std::chrono::steady_clock::now();
  ComputeGae(options_.ppo.gamma, options_.ppo.gae_lambda, &buffer_);
  ++update_;
  log->stats = updater_->Update(update_, buffer_, &rng_, params_.data());
  log->update_seconds = SecondsSince(update_start);
  log->update = update_;
  log->global_step = global_step_;
  return Status::Ok();
}

void PpoTrainer::MeanAction(const double* raw_obs, double* action) {
  nn::MatX<float> obs(spec_->obs_dim, 1);
  Observe(raw_obs, false, &obs, 0);
  nn::MlpCache<float> cache;
  agent_.actor().Forward(params_.data(), obs, &cache);
  for (int j = 0; j < spec_->act_dim; ++j) action[j] = cache.z.back()(j, 0);
}

PolicySnapshot PpoTrainer::Policy(uint64_t version) const {
  return MakePolicySnapshot(version, options_.env, agent_, options_.ppo, obs_norm_, params_.data());
}

Status PpoTrainer::Save(const std::string& path) const {
  BinaryWriter w;
  w.U64(kCheckpointMagic);
  w.U64(kCheckpointVersion);
  w.Str(options_.env);
  w.U64(static_cast<uint64_t>(agent_.NumParams()));
  w.U64(static_cast<uint64_t>(options_.ppo.n_envs));
  w.I64(update_);
  w.I64(global_step_);
  PpoState::Write(&w, params_, updater_->adam(), obs_norm_, reward_scaler_);
  w.F64Vec(reward_scaler_.returns());
  w.Str(RngText(rng_));
  for (size_t e = 0; e < envs_.size(); ++e) {
    envs_[e]->SaveTo(&w);
    w.F32s(current_obs_.col(static_cast<Eigen::Index>(e)).data(),
           static_cast<size_t>(spec_->obs_dim));
    w.F64(episode_oracle_[e]);
    w.F64(episode_train_[e]);
    w.I64(episode_length_[e]);
  }
  return w.CommitTo(path);
}

Status PpoTrainer::Load(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(BinaryReader r, BinaryReader::FromFile(path));
  if (r.U64() != kCheckpointMagic) return InvalidArgument("'" + path + "' is not a PPO checkpoint");
  if (r.U64() != kCheckpointVersion) {
    return InvalidArgument("'" + path + "' has an unsupported checkpoint version");
  }
  const std::string env = r.Str();
  const uint64_t num_params = r.U64(), n_envs = r.U64();
  if (!r.status().ok()) return r.status();
  if (env != options_.env || num_params != static_cast<uint64_t>(agent_.NumParams()) ||
      n_envs != static_cast<uint64_t>(options_.ppo.n_envs)) {
    return InvalidArgument(
        "'" + path + "' was written for env " + env + " with " + std::to_string(num_params) +
        " parameters and " + std::to_string(n_envs) + " envs; this run has " + options_.env + ", " +
        std::to_string(agent_.NumParams()) + " and " + std::to_string(options_.ppo.n_envs));
  }
  // read everything into temporaries first: a bad file changes nothing
  const int64_t update = r.I64(), global_step = r.I64();
  PpoState state;
  state.Read(&r, static_cast<size_t>(params_.size()), spec_->obs_dim);
  std::vector<double> returns(n_envs);
  r.F64sInto(returns.data(), n_envs, "running returns");
  std::istringstream rng_text(r.Str());
  std::mt19937_64 rng;
  if (!(rng_text >> rng)) r.Fail("bad RNG state");
  // the environments' states go into new environments: the live ones change only if all is well
  std::vector<std::unique_ptr<Environment>> envs(n_envs);
  nn::MatX<float> current(spec_->obs_dim, static_cast<Eigen::Index>(n_envs));
  std::vector<double> oracle(n_envs), train(n_envs);
  std::vector<int> length(n_envs);
  for (uint64_t e = 0; e < n_envs; ++e) {
    CLRVIS_ASSIGN_OR_RETURN(envs[e], make_env_());
    CLRVIS_RETURN_IF_ERROR(envs[e]->LoadFrom(&r));
    r.F32sInto(current.col(static_cast<Eigen::Index>(e)).data(),
               static_cast<size_t>(spec_->obs_dim), "current observation");
    oracle[e] = r.F64();
    train[e] = r.F64();
    length[e] = static_cast<int>(r.I64());
  }
  if (!r.status().ok()) return r.status();
  if (!r.at_end()) return InvalidArgument("'" + path + "' has trailing bytes");
  envs_ = std::move(envs);
  update_ = update;
  global_step_ = global_step;
  state.Apply(&params_, &updater_->adam(), &obs_norm_, &reward_scaler_);
  reward_scaler_.returns() = returns;
  rng_ = rng;
  current_obs_ = current;
  episode_oracle_ = oracle;
  episode_train_ = train;
  episode_length_ = length;
  return Status::Ok();
}

}  // namespace clrvis
