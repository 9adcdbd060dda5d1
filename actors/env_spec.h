// EnvSpec: what defines each of the paper's three tasks: its MJCF model, observation vector
// (Gym order), oracle reward (the paper's appendix), reset noise, frame skip, fixed episode
// length and the camera that shows what the reward depends on. Specs are immutable constants.
//
// Oracle rewards are functions of the observation alone, so a labeler that sees one state can
// be told its reward; the reward of a transition is the oracle reward of the state it reaches.
#pragma once

#include <mujoco/mujoco.h>

#include <random>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

struct EnvSpec {
  std::string name;         // config name: reacher | swimmer | half_cheetah
  std::string model_file;   // file name of the built-in model ("reacher.xml")
  int obs_dim = 0;
  int act_dim = 0;
  int frame_skip = 1;       // mj_step calls per env step
  int episode_length = 0;   // env steps; episodes always run to this length
  std::string camera;       // the model camera label frames are rendered from
  // the observation reads positions derived from qpos (xipos), so they are brought up to date
  // after each step (Gym reads them one substep stale; here obs and qpos always agree)
  bool needs_kinematics = false;

  // obs[obs_dim] from the simulation state
  void (*observe)(const mjModel* m, const mjData* d, double* obs) = nullptr;
  // the paper's ground-truth ("oracle") reward of an observation
  double (*oracle_reward)(const double* obs) = nullptr;
  // sets qpos/qvel of a freshly reset mjData (mj_forward runs afterwards)
  void (*reset_noise)(const mjModel* m, mjData* d, std::mt19937_64* rng) = nullptr;
};

// The three specs, in the paper's order.
const std::vector<EnvSpec>& AllEnvSpecs();
StatusOr<const EnvSpec*> FindEnvSpec(const std::string& name);

// The text of a built-in model ("reacher.xml"), compiled into the binary; empty if unknown.
const char* BuiltinModelXml(const std::string& model_file);

// Reacher's fixed target, in the bottom left of the label camera's view (world x, y).
inline constexpr double kReacherGoalX = -0.1;
inline constexpr double kReacherGoalY = -0.1;
// HalfCheetah's target body angle (rad): upright on its head with a slight tilt.
inline constexpr double kCheetahTargetAngle = 1.25;

}  // namespace clrvis
