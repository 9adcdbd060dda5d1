#include "learner/ppo_learner.h"

#include <cmath>
#include <sstream>

#include "core/binary_io.h"
#include "core/sampling.h"
#include "learner/ppo_state.h"

namespace clrvis {
namespace {

constexpr uint64_t kMagic = 0x4e524c4f50505643ull;  // "CVPPOLRN"
constexpr uint64_t kFormat = 2;                     // 2: rollout slots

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
  if (options.slots < 1 || options.slots > 65536) {
    return InvalidArgument("rollout slots must be 1..65536, not " + std::to_string(options.slots));
  }
  std::unique_ptr<PpoLearner> l(new PpoLearner(options, spec, activation));
  l->batch_ = batch;
  l->num_updates_ = options.total_steps / batch;
  l->params_.resize(l->agent_.NumParams());
  // the same initialisation as PpoTrainer with the same seed
  std::mt19937_64 init_rng(options.seed ^ 0x9e3779b97f4a7c15ull);
  l->agent_.Init(options.ppo.log_std_init, &init_rng, l->params_.data());
  l->updater_ = std::make_unique<PpoUpdater>(&l->agent_, options.ppo, l->num_updates_);
  // the rollout as one "env" of n_steps = batch, the slots' parts one after another; GAE is cut
  // at the end of each part
  l->buffer_.Resize(batch, 1, spec->obs_dim, spec->act_dim);
  l->raw_obs_.resize(spec->obs_dim, batch);
  l->raw_next_obs_.resize(spec->obs_dim, batch);
  l->oracle_.assign(batch, 0.f);
  l->next_norm_.resize(spec->obs_dim, batch);
  const int slots = options.slots;
  l->reward_scaler_.returns().assign(static_cast<size_t>(slots), 0.0);
  for (int k = 0; k < slots; ++k) l->slots_.push_back(FreshSlot(static_cast<uint32_t>(k)));
  l->start_ = l->slots_;
  l->episodes_.assign(static_cast<size_t>(slots), EpisodeRecord());
  int offset = 0;
  for (int k = 0; k < slots; ++k) {
    l->share_.push_back(SampleShare(batch, slots, k));
    l->offset_.push_back(offset);
    offset += l->share_.back();
  }
  l->filled_.assign(static_cast<size_t>(slots), 0);
  return l;
}

int PpoLearner::needed() const {
  int missing = 0;
  for (size_t k = 0; k < share_.size(); ++k) missing += share_[k] - filled_[k];
  return missing;
}

std::vector<PpoLearner::Missing> PpoLearner::MissingSteps() const {
  std::vector<Missing> out;
  for (size_t k = 0; k < share_.size(); ++k) {
    const int steps = share_[k] - filled_[k];
    if (steps > 0) out.push_back({static_cast<uint32_t>(k), steps, slots_[k]});
  }
  return out;
}

StatusOr<int> PpoLearner::AddChunk(const RolloutChunk& c) {
  CLRVIS_RETURN_IF_ERROR(c.Validate(obs_dim_, act_dim_));
  if (c.slot >= slots_.size()) {
    return InvalidArgument("chunk " + std::to_string(c.sequence_number) + " of " + c.actor_id +
                           " is of slot " + std::to_string(c.slot) + "; the run has " +
                           std::to_string(slots_.size()));
  }
  const size_t k = c.slot;
  const SlotState& at = slots_[k];
  // every slot's physics has the size of the first the actors sent (the environment's state)
  if (physics_size_ != 0 && c.end.physics.size() != physics_size_) {
    return InvalidArgument("chunk " + std::to_string(c.sequence_number) + " of " + c.actor_id +
                           " ends in a state of " + std::to_string(c.end.physics.size()) +
                           " values; the environment's has " + std::to_string(physics_size_));
  }
  if (c.first_step > at.steps) {
    return InvalidArgument("chunk " + std::to_string(c.sequence_number) + " of " + c.actor_id +
                           " starts slot " + std::to_string(k) + " at step " +
                           std::to_string(c.first_step) + ", which is at " +
                           std::to_string(at.steps) + ": steps between are missing");
  }
  // rows this rollout has already (the chunk, or one of the same steps, came before)
  const int skip = static_cast<int>(at.steps - c.first_step);
  if (skip >= c.steps) return 0;
  const int take = c.steps - skip;
  if (take > share_[k] - filled_[k]) {
    return InvalidArgument("chunk " + std::to_string(c.sequence_number) + " of " + c.actor_id +
                           " steps slot " + std::to_string(k) + " past its part of the rollout");
  }
  for (int t = 0; t < take; ++t) {
    const int row = skip + t;
    const int i = offset_[k] + filled_[k] + t;
    for (int d = 0; d < obs_dim_; ++d) {
      raw_obs_(d, i) = c.obs[row * obs_dim_ + d];
      raw_next_obs_(d, i) = c.next_obs[row * obs_dim_ + d];
    }
    for (int d = 0; d < act_dim_; ++d) buffer_.actions(d, i) = c.actions[row * act_dim_ + d];
    buffer_.log_probs(i) = c.log_probs[row];
    buffer_.terminated[i] = c.terminated[row] != 0;
    buffer_.truncated[i] = c.truncated[row] != 0;
    oracle_[i] = c.oracle_rewards[row];
  }
  filled_[k] += take;
  slots_[k] = c.end;
  physics_size_ = c.end.physics.size();
  return take;
}

Status PpoLearner::Update(RewardSource* reward, UpdateLog* log) {
  if (!ready()) {
    return FailedPrecondition("the rollout has " + std::to_string(batch_ - needed()) + " of " +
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

  // transition by transition, slot by slot: scale rewards, log episodes, and cut GAE at the end
  // of each slot's part without touching the episode flags it bootstraps by
  std::vector<uint8_t> episode_truncated = buffer_.truncated;
  for (size_t k = 0; k < share_.size(); ++k) {
    EpisodeRecord& ep = episodes_[k];
    for (int i = offset_[k]; i < offset_[k] + share_[k]; ++i) {
      const bool done = buffer_.terminated[i] || buffer_.truncated[i];
      buffer_.rewards(i) = static_cast<float>(
          c.normalize_reward ? reward_scaler_.Scale(static_cast<int>(k), rewards_(i), done)
                             : rewards_(i));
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
    }
    const int last = offset_[k] + share_[k] - 1;
    if (share_[k] > 0 && !buffer_.terminated[last]) buffer_.truncated[last] = 1;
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
  std::fill(filled_.begin(), filled_.end(), 0);
  start_ = slots_;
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
  // where the rollout being gathered started: a resumed learner gathers it again
  w.U64(start_.size());
  for (size_t k = 0; k < start_.size(); ++k) {
    WriteSlotState(&w, start_[k]);
    w.F64(reward_scaler_.returns()[k]);
    const EpisodeRecord& ep = episodes_[k];
    w.I64(ep.global_step);
    w.F64(ep.oracle_return);
    w.F64(ep.train_return);
    w.I64(ep.length);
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
  const uint64_t num_slots = r.U64();
  if (r.status().ok() && num_slots != slots_.size()) {
    return InvalidArgument("'" + path + "' was written for " + std::to_string(num_slots) +
                           " rollout slots; this run has " + std::to_string(slots_.size()));
  }
  std::vector<SlotState> slots(slots_.size());
  std::vector<double> returns(slots_.size());
  std::vector<EpisodeRecord> episodes(slots_.size());
  for (size_t k = 0; r.status().ok() && k < slots.size(); ++k) {
    slots[k] = ReadSlotState(&r);
    returns[k] = r.F64();
    episodes[k].global_step = r.I64();
    episodes[k].oracle_return = r.F64();
    episodes[k].train_return = r.F64();
    episodes[k].length = static_cast<int>(r.I64());
    if (r.status().ok() && slots[k].slot != k)
      r.Fail("slot " + std::to_string(k) + " out of order");
  }
  if (!r.status().ok()) return r.status();
  update_ = update;
  global_step_ = global_step;
  state.Apply(&params_, &updater_->adam(), &obs_norm_, &reward_scaler_);
  reward_scaler_.returns() = returns;
  slots_ = start_ = slots;
  episodes_ = episodes;
  rng_ = rng;
  std::fill(filled_.begin(), filled_.end(), 0);
  return Status::Ok();
}

}  // namespace clrvis
