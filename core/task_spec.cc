#include "core/task_spec.h"

#include <cmath>

namespace clrvis {
namespace {

// Reacher's obs[8..10] is fingertip - target: reward_dist of Gym's Reacher, minus the
// fingertip-target distance (control cost dropped)
double ReacherReward(const double* obs) {
  return -std::sqrt(obs[8] * obs[8] + obs[9] * obs[9] + obs[10] * obs[10]);
}

// Swimmer's obs[1], obs[2] are the two rotor angles: bent the same way, a horseshoe, not a Z
double SwimmerReward(const double* obs) { return obs[1] * obs[2]; }

// HalfCheetah's obs[1] is the body angle (rooty): stand on its head
double CheetahReward(const double* obs) { return -std::abs(obs[1] - kCheetahTargetAngle); }

}  // namespace

const std::vector<TaskSpec>& AllTasks() {
  static const std::vector<TaskSpec> tasks = {
      {"reacher", 11, 2, 50, ReacherReward},
      {"swimmer", 8, 2, 1000, SwimmerReward},
      {"half_cheetah", 17, 6, 1000, CheetahReward},
  };
  return tasks;
}

const std::vector<std::string>& KnownEnvNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const TaskSpec& t : AllTasks()) n.push_back(t.name);
    return n;
  }();
  return names;
}

StatusOr<const TaskSpec*> FindTask(const std::string& name) {
  for (const TaskSpec& t : AllTasks()) {
    if (t.name == name) return &t;
  }
  return InvalidArgument("unknown environment '" + name +
                         "': expected one of reacher, swimmer, half_cheetah");
}

}  // namespace clrvis
