#include "actors/env.h"

#include <algorithm>
#include <cstring>
#include <fstream>

#include "actors/mujoco_errors.h"

namespace clrvis {
namespace {

// the warnings a step can raise: an unstable simulation, or a model too large for its stack
bool AnyWarning(const mjData* d, int* counts) {
  bool any = false;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number != counts[i]) any = true;
    counts[i] = d->warning[i].number;
  }
  return any;
}

}  // namespace

StatusOr<mjModel*> LoadModel(const EnvSpec& spec, const std::string& model_file) {
  InstallMujocoHandlers();
  char error[1024] = {0};
  mjModel* model = nullptr;
  Status status = GuardMujoco("loading model", [&]() -> Status {
    if (!model_file.empty()) {
      if (!std::ifstream(model_file)) {
        return NotFound("model file '" + model_file + "' cannot be opened");
      }
      model = mj_loadXML(model_file.c_str(), nullptr, error, sizeof(error));
      if (model == nullptr) {
        return InvalidArgument("model file '" + model_file +
                               "' is not a valid MJCF model: " + error);
      }
      return Status::Ok();
    }
    const char* xml = BuiltinModelXml(spec.model_file);
    if (xml == nullptr || *xml == '\0') {
      return NotFound("no built-in model '" + spec.model_file + "'");
    }
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const int size = static_cast<int>(std::strlen(xml));
    if (mj_makeEmptyFileVFS(vfs.get(), spec.model_file.c_str(), size) != 0) {
      return Internal("cannot make a MuJoCo VFS file for '" + spec.model_file + "'");
    }
    const int index = mj_findFileVFS(vfs.get(), spec.model_file.c_str());
    std::memcpy(vfs->filedata[index], xml, size);
    model = mj_loadXML(spec.model_file.c_str(), vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    if (model == nullptr) {
      return Internal("built-in model '" + spec.model_file + "' does not load: " + error);
    }
    return Status::Ok();
  });
  if (!status.ok()) {
    if (model != nullptr) mj_deleteModel(model);
    return status;
  }
  return model;
}

EnvironmentFactory EnvFactory(const std::string& env_name, const std::string& model_file) {
  return [env_name, model_file]() -> StatusOr<std::unique_ptr<Environment>> {
    CLRVIS_ASSIGN_OR_RETURN(std::unique_ptr<Env> env, Env::Create(env_name, model_file));
    return std::unique_ptr<Environment>(std::move(env));
  };
}

StatusOr<std::unique_ptr<Env>> Env::Create(const std::string& env_name,
                                           const std::string& model_file) {
  CLRVIS_ASSIGN_OR_RETURN(const EnvSpec* spec, FindEnvSpec(env_name));
  CLRVIS_ASSIGN_OR_RETURN(mjModel * model, LoadModel(*spec, model_file));
  const std::string source = model_file.empty() ? "built-in " + spec->model_file : model_file;
  if (model->nu != spec->act_dim) {
    const int nu = model->nu;
    mj_deleteModel(model);
    return InvalidArgument("model '" + source + "' has " + std::to_string(nu) +
                           " actuators, environment '" + env_name + "' expects " +
                           std::to_string(spec->act_dim));
  }
  if (mj_name2id(model, mjOBJ_CAMERA, spec->camera.c_str()) < 0) {
    mj_deleteModel(model);
    return InvalidArgument("model '" + source + "' has no camera named '" + spec->camera + "'");
  }
  mjData* data = nullptr;
  Status made = GuardMujoco("making data", [&]() -> Status {
    data = mj_makeData(model);
    return data != nullptr ? Status::Ok() : Internal("mj_makeData returned null");
  });
  if (!made.ok()) {
    mj_deleteModel(model);
    return made;
  }
  return std::unique_ptr<Env>(new Env(spec, model, data));
}

Env::Env(const EnvSpec* spec, mjModel* model, mjData* data)
    : spec_(spec), model_(model), data_(data), obs_(spec->obs_dim, 0.0) {
  for (int i = 0; i < model_->nu; ++i) {
    const bool limited = model_->actuator_ctrllimited[i] != 0;
    action_low_.push_back(limited ? model_->actuator_ctrlrange[2 * i] : -mjMAXVAL);
    action_high_.push_back(limited ? model_->actuator_ctrlrange[2 * i + 1] : mjMAXVAL);
  }
}

Env::~Env() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

Status Env::Reset(std::optional<uint64_t> seed) {
  if (seed.has_value()) rng_.seed(*seed);
  return GuardMujoco("reset", [&]() -> Status {
    mj_resetData(model_, data_);
    spec_->reset_noise(model_, data_, &rng_);
    mj_forward(model_, data_);
    int counts[mjNWARNING];
    AnyWarning(data_, counts);
    spec_->observe(model_, data_, obs_.data());
    step_ = 0;
    needs_reset_ = false;
    return Status::Ok();
  });
}

Status Env::SetState(const double* qpos, const double* qvel) {
  return GuardMujoco("set state", [&]() -> Status {
    for (int i = 0; i < model_->nq; ++i) data_->qpos[i] = qpos[i];
    for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = qvel[i];
    mj_forward(model_, data_);
    spec_->observe(model_, data_, obs_.data());
    needs_reset_ = step_ >= spec_->episode_length;
    return Status::Ok();
  });
}

namespace {
// the arrays of mjData a snapshot holds, in order
template <typename Fn>
void ForEachStateArray(const mjModel* m, mjData* d, Fn&& fn) {
  fn(&d->time, 1);
  fn(d->qpos, m->nq);
  fn(d->qvel, m->nv);
  fn(d->act, m->na);
  fn(d->qacc_warmstart, m->nv);
  fn(d->ctrl, m->nu);
}
}  // namespace

void Env::PhysicsInto(std::vector<double>* out) const {
  out->clear();
  ForEachStateArray(model_, data_,
                    [&](const mjtNum* x, int n) { out->insert(out->end(), x, x + n); });
}

std::vector<double> Env::Physics() const {
  std::vector<double> physics;
  PhysicsInto(&physics);
  return physics;
}

EnvSnapshot Env::Snapshot() const {
  EnvSnapshot s;
  s.physics = Physics();
  s.step = step_;
  s.needs_reset = needs_reset_;
  std::ostringstream rng;
  rng << rng_;
  s.rng = rng.str();
  return s;
}

void Env::SaveTo(BinaryWriter* out) const {
  const EnvSnapshot s = Snapshot();
  out->F64Vec(s.physics);
  out->I64(s.step);
  out->U64(s.needs_reset ? 1 : 0);
  out->Str(s.rng);
}

Status Env::LoadFrom(BinaryReader* in) {
  EnvSnapshot s;
  s.physics = in->F64s();
  s.step = static_cast<int>(in->I64());
  s.needs_reset = in->U64() != 0;
  s.rng = in->Str();
  if (!in->status().ok()) return in->status();
  return Restore(s);
}

Status Env::Restore(const EnvSnapshot& s) {
  std::istringstream rng(s.rng);
  std::mt19937_64 restored;
  if (!(rng >> restored)) return InvalidArgument(spec_->name + " snapshot has a bad rng state");
  CLRVIS_RETURN_IF_ERROR(SetPhysics(s.physics, s.step));
  needs_reset_ = s.needs_reset;
  rng_ = restored;
  return Status::Ok();
}

Status Env::SetPhysics(const std::vector<double>& physics, int step_in_episode) {
  size_t want = 0;
  ForEachStateArray(model_, data_, [&](const mjtNum*, int n) { want += n; });
  if (physics.size() != want) {
    return InvalidArgument(spec_->name + " state holds " + std::to_string(physics.size()) +
                           " physics values, expected " + std::to_string(want));
  }
  if (step_in_episode < 0 || step_in_episode > spec_->episode_length) {
    return InvalidArgument(spec_->name + " state at episode step " +
                           std::to_string(step_in_episode) + " of " +
                           std::to_string(spec_->episode_length));
  }
  return GuardMujoco("restore", [&]() -> Status {
    auto copy_in = [&] {
      size_t at = 0;
      ForEachStateArray(model_, data_, [&](mjtNum* x, int n) {
        std::copy(physics.begin() + at, physics.begin() + at + n, x);
        at += n;
      });
    };
    copy_in();
    mj_forward(model_, data_);
    copy_in();  // mj_forward overwrote the solver's warm start with this state's qacc
    spec_->observe(model_, data_, obs_.data());
    step_ = step_in_episode;
    needs_reset_ = false;
    return Status::Ok();
  });
}

Status Env::Step(const double* action, StepResult* result) {
  if (needs_reset_) {
    return FailedPrecondition(spec_->name + ": Step() before Reset() or after the episode ended");
  }
  for (int i = 0; i < model_->nu; ++i) {
    data_->ctrl[i] = std::clamp(action[i], action_low_[i], action_high_[i]);
  }
  int counts[mjNWARNING];
  AnyWarning(data_, counts);
  Status status = GuardMujoco("step", [&]() -> Status {
    for (int k = 0; k < spec_->frame_skip; ++k) mj_step(model_, data_);
    if (spec_->needs_kinematics) {
      mj_kinematics(model_, data_);
      mj_comPos(model_, data_);
    }
    return Status::Ok();
  });
  if (status.ok() && AnyWarning(data_, counts)) {
    status = Internal(spec_->name + ": MuJoCo warning at step " + std::to_string(step_) +
                      " (simulation unstable?): " + LastMujocoWarning());
  }
  if (!status.ok()) {
    needs_reset_ = true;
    return status;
  }
  spec_->observe(model_, data_, obs_.data());
  ++step_;
  result->oracle_reward = spec_->oracle_reward(obs_.data());
  result->terminated = false;
  result->truncated = step_ >= spec_->episode_length;
  if (result->truncated) needs_reset_ = true;
  return Status::Ok();
}

}  // namespace clrvis
