// EnvSpec: the MuJoCo side of each of the paper's three tasks (core/task_spec.h holds its sizes,
// episode length and oracle reward): its MJCF model, how the observation vector (Gym order) is
// read from the simulation, reset noise, frame skip and the camera that shows what the reward
// depends on. Specs are immutable constants. The reward of a transition is the oracle reward
// of the state it reaches.
#pragma once

#include <mujoco/mujoco.h>

#include <random>
#include <string>
#include <vector>

#include "core/status.h"
#include "core/task_spec.h"

namespace clrvis {

// The task's name, sizes, episode length and oracle reward, and how to simulate it.
struct EnvSpec : TaskSpec {
  std::string model_file;  // file name of the built-in model ("reacher.xml")
  int frame_skip = 1;      // mj_step calls per env step
  std::string camera;      // the model camera label frames are rendered from
  // the observation reads positions derived from qpos (xipos), so they are brought up to date
  // after each step (Gym reads them one substep stale; here obs and qpos always agree)
  bool needs_kinematics = false;

  // obs[obs_dim] from the simulation state
  void (*observe)(const mjModel* m, const mjData* d, double* obs) = nullptr;
  // sets qpos/qvel of a freshly reset mjData (mj_forward runs afterwards)
  void (*reset_noise)(const mjModel* m, mjData* d, std::mt19937_64* rng) = nullptr;
};

// The three specs, in the paper's order.
const std::vector<EnvSpec>& AllEnvSpecs();
StatusOr<const EnvSpec*> FindEnvSpec(const std::string& name);

// The text of a built-in model ("reacher.xml"), compiled into the binary; empty if unknown.
const char* BuiltinModelXml(const std::string& model_file);

}  // namespace clrvis
