#include "actors/env_spec.h"

#include <cmath>

namespace clrvis {
namespace {

void AddUniform(double low, double high, int n, double* x, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(low, high);
  for (int i = 0; i < n; ++i) x[i] += u(*rng);
}

// --- reacher: obs = cos(q0,q1), sin(q0,q1), target xy, qvel(q0,q1), fingertip - target (xyz)
void ReacherObserve(const mjModel* m, const mjData* d, double* obs) {
  // a lookup among five bodies: cheaper than any cache would be worth
  const int fingertip = mj_name2id(m, mjOBJ_BODY, "fingertip");
  const int target = mj_name2id(m, mjOBJ_BODY, "target");
  obs[0] = std::cos(d->qpos[0]);
  obs[1] = std::cos(d->qpos[1]);
  obs[2] = std::sin(d->qpos[0]);
  obs[3] = std::sin(d->qpos[1]);
  obs[4] = d->qpos[2];
  obs[5] = d->qpos[3];
  obs[6] = d->qvel[0];
  obs[7] = d->qvel[1];
  for (int k = 0; k < 3; ++k) obs[8 + k] = d->xipos[3 * fingertip + k] - d->xipos[3 * target + k];
}

void ReacherReset(const mjModel* m, mjData* d, std::mt19937_64* rng) {
  AddUniform(-0.1, 0.1, m->nq, d->qpos, rng);
  d->qpos[2] = kReacherGoalX;  // the target is fixed, not sampled
  d->qpos[3] = kReacherGoalY;
  AddUniform(-0.005, 0.005, m->nv, d->qvel, rng);
  d->qvel[2] = 0;
  d->qvel[3] = 0;
}

// --- swimmer: obs = qpos[2:] (body rotation, two rotor angles), qvel (5)
void SwimmerObserve(const mjModel* m, const mjData* d, double* obs) {
  for (int i = 2; i < m->nq; ++i) *obs++ = d->qpos[i];
  for (int i = 0; i < m->nv; ++i) *obs++ = d->qvel[i];
}

void SwimmerReset(const mjModel* m, mjData* d, std::mt19937_64* rng) {
  AddUniform(-0.1, 0.1, m->nq, d->qpos, rng);
  AddUniform(-0.1, 0.1, m->nv, d->qvel, rng);
}

// --- half cheetah: obs = qpos[1:] (rootz, rooty, six joints), qvel (9)
void CheetahObserve(const mjModel* m, const mjData* d, double* obs) {
  for (int i = 1; i < m->nq; ++i) *obs++ = d->qpos[i];
  for (int i = 0; i < m->nv; ++i) *obs++ = d->qvel[i];
}

void CheetahReset(const mjModel* m, mjData* d, std::mt19937_64* rng) {
  AddUniform(-0.1, 0.1, m->nq, d->qpos, rng);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] += 0.1 * n(*rng);
}

}  // namespace

const std::vector<EnvSpec>& AllEnvSpecs() {
  static const std::vector<EnvSpec> specs = [] {
    const std::vector<TaskSpec>& tasks = AllTasks();  // reacher, swimmer, half_cheetah
    std::vector<EnvSpec> s(3);
    s[0] = {tasks[0], "reacher.xml", 2, "label", true, ReacherObserve, ReacherReset};
    s[1] = {tasks[1], "swimmer.xml", 4, "label", false, SwimmerObserve, SwimmerReset};
    s[2] = {tasks[2], "half_cheetah.xml", 5, "label", false, CheetahObserve, CheetahReset};
    return s;
  }();
  return specs;
}

StatusOr<const EnvSpec*> FindEnvSpec(const std::string& name) {
  CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* task, FindTask(name));
  for (const auto& spec : AllEnvSpecs()) {
    if (spec.name == task->name) return &spec;
  }
  return Internal("no simulation of the task '" + name + "'");
}

}  // namespace clrvis
