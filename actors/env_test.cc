#include "actors/env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

namespace clrvis {
namespace {

std::unique_ptr<Env> MakeEnv(const std::string& name) {
  auto env = Env::Create(name);
  EXPECT_TRUE(env.ok()) << env.status().ToString();
  return env.ok() ? std::move(env).value() : nullptr;
}

// Gym's observation sizes, action sizes and the paper's fixed episode lengths
TEST(EnvTest, DimensionsMatchGym) {
  struct Want {
    const char* name;
    int obs, act, length;
  };
  for (const Want& w : {Want{"reacher", 11, 2, 50}, Want{"swimmer", 8, 2, 1000},
                        Want{"half_cheetah", 17, 6, 1000}}) {
    auto env = MakeEnv(w.name);
    ASSERT_NE(env, nullptr);
    EXPECT_EQ(env->obs_dim(), w.obs) << w.name;
    EXPECT_EQ(env->act_dim(), w.act) << w.name;
    EXPECT_EQ(env->spec().episode_length, w.length) << w.name;
    for (int i = 0; i < env->act_dim(); ++i) {
      EXPECT_EQ(env->action_low()[i], -1.0);
      EXPECT_EQ(env->action_high()[i], 1.0);
    }
  }
}

// Reacher, arm stretched along +x: fingertip at (0.21, 0), target fixed at (-0.1, -0.1)
TEST(EnvTest, ReacherObservationOrderAndReward) {
  auto env = MakeEnv("reacher");
  ASSERT_NE(env, nullptr);
  ASSERT_TRUE(env->Reset(0).ok());
  // the target is fixed at the goal whatever the seed
  EXPECT_DOUBLE_EQ(env->obs()[4], kReacherGoalX);
  EXPECT_DOUBLE_EQ(env->obs()[5], kReacherGoalY);

  const double qpos[4] = {0.0, 0.5, kReacherGoalX, kReacherGoalY};
  const double qvel[4] = {0.3, -0.2, 0, 0};
  ASSERT_TRUE(env->SetState(qpos, qvel).ok());
  const double* o = env->obs();
  EXPECT_NEAR(o[0], 1.0, 1e-12);            // cos q0
  EXPECT_NEAR(o[1], std::cos(0.5), 1e-12);  // cos q1
  EXPECT_NEAR(o[2], 0.0, 1e-12);            // sin q0
  EXPECT_NEAR(o[3], std::sin(0.5), 1e-12);  // sin q1
  EXPECT_NEAR(o[4], kReacherGoalX, 1e-12);  // target x
  EXPECT_NEAR(o[5], kReacherGoalY, 1e-12);  // target y
  EXPECT_NEAR(o[6], 0.3, 1e-12);            // qvel q0
  EXPECT_NEAR(o[7], -0.2, 1e-12);           // qvel q1
  // fingertip = (0.1 + 0.11 cos 0.5, 0.11 sin 0.5)
  const double fx = 0.1 + 0.11 * std::cos(0.5), fy = 0.11 * std::sin(0.5);
  EXPECT_NEAR(o[8], fx - kReacherGoalX, 1e-9);
  EXPECT_NEAR(o[9], fy - kReacherGoalY, 1e-9);
  EXPECT_NEAR(o[10], 0.0, 1e-9);
  const double dist = std::hypot(fx - kReacherGoalX, fy - kReacherGoalY);
  EXPECT_NEAR(env->OracleReward(), -dist, 1e-9);

  // arm stretched straight: distance sqrt(0.31^2 + 0.1^2) by hand
  const double straight[4] = {0, 0, kReacherGoalX, kReacherGoalY};
  const double still[4] = {0, 0, 0, 0};
  ASSERT_TRUE(env->SetState(straight, still).ok());
  EXPECT_NEAR(env->OracleReward(), -std::sqrt(0.31 * 0.31 + 0.1 * 0.1), 1e-9);
}

// HalfCheetah: obs = qpos[1:], qvel; reward -|body angle - 1.25|
TEST(EnvTest, HalfCheetahObservationOrderAndReward) {
  auto env = MakeEnv("half_cheetah");
  ASSERT_NE(env, nullptr);
  ASSERT_TRUE(env->Reset(0).ok());
  std::vector<double> qpos(9), qvel(9);
  for (int i = 0; i < 9; ++i) {
    qpos[i] = 0.01 * i;
    qvel[i] = -0.1 * i;
  }
  qpos[2] = 1.0;  // rooty, the body angle
  ASSERT_TRUE(env->SetState(qpos.data(), qvel.data()).ok());
  const double* o = env->obs();
  for (int i = 1; i < 9; ++i) EXPECT_DOUBLE_EQ(o[i - 1], qpos[i]) << i;
  for (int i = 0; i < 9; ++i) EXPECT_DOUBLE_EQ(o[8 + i], qvel[i]) << i;
  EXPECT_NEAR(env->OracleReward(), -0.25, 1e-12);
  qpos[2] = 1.25;
  ASSERT_TRUE(env->SetState(qpos.data(), qvel.data()).ok());
  EXPECT_NEAR(env->OracleReward(), 0.0, 1e-12);
}

// Swimmer: obs = qpos[2:], qvel; reward = product of the two rotor angles
TEST(EnvTest, SwimmerObservationOrderAndReward) {
  auto env = MakeEnv("swimmer");
  ASSERT_NE(env, nullptr);
  ASSERT_TRUE(env->Reset(0).ok());
  const double qpos[5] = {3.0, -2.0, 0.1, 0.5, -0.4};
  const double qvel[5] = {1, 2, 3, 4, 5};
  ASSERT_TRUE(env->SetState(qpos, qvel).ok());
  const double* o = env->obs();
  EXPECT_DOUBLE_EQ(o[0], 0.1);
  EXPECT_DOUBLE_EQ(o[1], 0.5);
  EXPECT_DOUBLE_EQ(o[2], -0.4);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(o[3 + i], qvel[i]);
  EXPECT_NEAR(env->OracleReward(), -0.2, 1e-12);  // a Z shape scores below zero
}

std::vector<double> Rollout(Env* env, uint64_t seed, int steps) {
  std::vector<double> trace;
  EXPECT_TRUE(env->Reset(seed).ok());
  std::vector<double> action(env->act_dim());
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < env->act_dim(); ++i) action[i] = std::sin(0.1 * t + i);
    StepResult r;
    EXPECT_TRUE(env->Step(action.data(), &r).ok());
    trace.insert(trace.end(), env->obs(), env->obs() + env->obs_dim());
    trace.push_back(r.oracle_reward);
  }
  return trace;
}

// same seed, same actions: bit-identical; another seed: another start
TEST(EnvTest, DeterministicUnderSeed) {
  for (const char* name : {"reacher", "swimmer", "half_cheetah"}) {
    auto a = MakeEnv(name);
    auto b = MakeEnv(name);
    ASSERT_NE(a, nullptr);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(Rollout(a.get(), 42, 40), Rollout(b.get(), 42, 40)) << name;
    EXPECT_NE(Rollout(a.get(), 42, 40), Rollout(b.get(), 43, 40)) << name;
    // reseeding the same env replays it
    EXPECT_EQ(Rollout(a.get(), 5, 10), Rollout(a.get(), 5, 10)) << name;
  }
}

// truncated exactly at the episode length, never before, never terminated
TEST(EnvTest, EpisodesEndExactlyAtTheirLength) {
  for (const char* name : {"reacher", "swimmer", "half_cheetah"}) {
    auto env = MakeEnv(name);
    ASSERT_NE(env, nullptr);
    ASSERT_TRUE(env->Reset(1).ok());
    std::vector<double> action(env->act_dim(), 0.5);
    const int length = env->spec().episode_length;
    StepResult r;
    for (int t = 1; t <= length; ++t) {
      ASSERT_TRUE(env->Step(action.data(), &r).ok()) << name << " step " << t;
      EXPECT_FALSE(r.terminated);
      ASSERT_EQ(r.truncated, t == length) << name << " step " << t;
    }
    const Status after = env->Step(action.data(), &r);
    EXPECT_EQ(after.code(), StatusCode::kFailedPrecondition) << name;
    EXPECT_TRUE(env->Reset().ok());
    EXPECT_TRUE(env->Step(action.data(), &r).ok());
  }
}

// actions outside the actuator range act as the range's end, as MuJoCo's ctrllimited does
TEST(EnvTest, ActionsAreClippedToTheRange) {
  auto a = MakeEnv("reacher");
  auto b = MakeEnv("reacher");
  ASSERT_TRUE(a->Reset(3).ok());
  ASSERT_TRUE(b->Reset(3).ok());
  const double big[2] = {7.0, -9.0}, edge[2] = {1.0, -1.0};
  StepResult r;
  ASSERT_TRUE(a->Step(big, &r).ok());
  ASSERT_TRUE(b->Step(edge, &r).ok());
  for (int i = 0; i < a->obs_dim(); ++i) EXPECT_DOUBLE_EQ(a->obs()[i], b->obs()[i]);
}

// a NaN action makes MuJoCo warn; the warning is a Status, not a crash or an exit
TEST(EnvTest, MujocoWarningBecomesStatus) {
  auto env = MakeEnv("half_cheetah");
  ASSERT_TRUE(env->Reset(0).ok());
  std::vector<double> action(6, std::numeric_limits<double>::quiet_NaN());
  StepResult r;
  const Status s = env->Step(action.data(), &r);
  EXPECT_EQ(s.code(), StatusCode::kInternal);
  EXPECT_NE(s.message().find("MuJoCo warning"), std::string::npos) << s.message();
  // the env wants a reset and works after it
  std::vector<double> zero(6, 0.0);
  EXPECT_EQ(env->Step(zero.data(), &r).code(), StatusCode::kFailedPrecondition);
  ASSERT_TRUE(env->Reset().ok());
  EXPECT_TRUE(env->Step(zero.data(), &r).ok());
}

// a snapshot taken mid-episode continues bit for bit in another env object
TEST(EnvTest, SnapshotRestoreContinuesBitForBit) {
  for (const char* name : {"reacher", "swimmer", "half_cheetah"}) {
    auto a = MakeEnv(name);
    auto b = MakeEnv(name);
    Rollout(a.get(), 21, 17);
    const EnvSnapshot snap = a->Snapshot();
    ASSERT_TRUE(b->Restore(snap).ok());
    for (int i = 0; i < a->obs_dim(); ++i) EXPECT_EQ(a->obs()[i], b->obs()[i]) << name;
    std::vector<double> action(a->act_dim(), 0.3);
    StepResult ra, rb;
    for (int t = 0; t < 25; ++t) {
      ASSERT_TRUE(a->Step(action.data(), &ra).ok());
      ASSERT_TRUE(b->Step(action.data(), &rb).ok());
      if (ra.truncated) {
        ASSERT_TRUE(a->Reset().ok());
        ASSERT_TRUE(b->Reset().ok());
      }
    }
    for (int i = 0; i < a->obs_dim(); ++i) EXPECT_EQ(a->obs()[i], b->obs()[i]) << name;
    EXPECT_EQ(a->step_in_episode(), b->step_in_episode());
  }
  auto env = MakeEnv("reacher");
  EnvSnapshot bad;
  bad.physics.resize(3);
  EXPECT_EQ(env->Restore(bad).code(), StatusCode::kInvalidArgument);
}

TEST(EnvTest, UnknownEnvironmentIsAClearError) {
  auto env = Env::Create("hopper");
  ASSERT_FALSE(env.ok());
  EXPECT_EQ(env.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(env.status().message().find("'hopper'"), std::string::npos);
}

TEST(EnvTest, MissingModelFileIsAClearError) {
  auto env = Env::Create("reacher", "/nonexistent/reacher.xml");
  ASSERT_FALSE(env.ok());
  EXPECT_EQ(env.status().code(), StatusCode::kNotFound);
  EXPECT_NE(env.status().message().find("/nonexistent/reacher.xml"), std::string::npos);
}

TEST(EnvTest, MalformedModelFileIsAClearError) {
  const std::string path = ::testing::TempDir() + "/broken.xml";
  std::ofstream(path) << "<mujoco model=\"x\"><worldbody><body><geom type=\"sphere\"";
  auto env = Env::Create("reacher", path);
  ASSERT_FALSE(env.ok());
  EXPECT_EQ(env.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(env.status().message().find(path), std::string::npos) << env.status().message();
  EXPECT_NE(env.status().message().find("not a valid MJCF"), std::string::npos);
}

// a valid model that is not this environment's (wrong actuators) is refused by name
TEST(EnvTest, ModelOfTheWrongShapeIsRefused) {
  const std::string path = ::testing::TempDir() + "/one_motor.xml";
  std::ofstream(path) << "<mujoco><worldbody><body><joint name='j' type='hinge'/>"
                         "<geom type='sphere' size='.1'/></body></worldbody>"
                         "<actuator><motor joint='j'/></actuator></mujoco>";
  auto env = Env::Create("reacher", path);
  ASSERT_FALSE(env.ok());
  EXPECT_NE(env.status().message().find("1 actuators"), std::string::npos)
      << env.status().message();
}

// the shipped model files load from disk the same as the built-in copies
TEST(EnvTest, ModelFilesOnDiskMatchTheBuiltInOnes) {
  for (const char* name : {"reacher", "swimmer", "half_cheetah"}) {
    const std::string path =
        std::string(CLRVIS_SOURCE_DIR) + "/actors/models/" + std::string(name) + ".xml";
    auto from_file = Env::Create(name, path);
    ASSERT_TRUE(from_file.ok()) << from_file.status().ToString();
    auto builtin = MakeEnv(name);
    EXPECT_EQ(Rollout(from_file->get(), 9, 20), Rollout(builtin.get(), 9, 20)) << name;
  }
}

}  // namespace
}  // namespace clrvis
