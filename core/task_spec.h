// TaskSpec: what every node may know of the paper's three tasks without simulating them: the
// config name, the sizes of the observation and action vectors, the fixed episode length and
// the oracle reward (the paper's appendix A) as a function of the observation alone, so a
// labeler that sees one state can be told its reward. The MuJoCo side of a task (model, camera,
// reset noise, how the observation is read) is actors/env_spec.h. Specs are immutable constants.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct TaskSpec {
  std::string name;  // config name: reacher | swimmer | half_cheetah
  int obs_dim = 0;
  int act_dim = 0;
  int episode_length = 0;  // env steps; episodes always run to this length
  // the paper's ground-truth ("oracle") reward of an observation
  double (*oracle_reward)(const double* obs) = nullptr;
};

// The three tasks, in the paper's order.
const std::vector<TaskSpec>& AllTasks();
// Their names, in the same order ("reacher", "swimmer", "half_cheetah").
const std::vector<std::string>& KnownEnvNames();
// An error names the unknown task and lists the known ones.
StatusOr<const TaskSpec*> FindTask(const std::string& name);

// Reacher's fixed target, in the bottom left of the label camera's view (world x, y).
inline constexpr double kReacherGoalX = -0.1;
inline constexpr double kReacherGoalY = -0.1;
// HalfCheetah's target body angle (rad): upright on its head with a slight tilt.
inline constexpr double kCheetahTargetAngle = 1.25;

}  // namespace clrvis
