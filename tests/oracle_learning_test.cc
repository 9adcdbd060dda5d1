// PPO on the oracle reward clearly solves each task, with the shipped configs, against a
// uniform random policy measured in the same test. Thresholds are what a visibly solved task
// scores (see docs/algorithms.md, "Oracle baseline"): Reacher holds the fingertip on the target
// after the approach (random ~ -10); Swimmer curls into a horseshoe with both rotors near their
// limits (max ~3046, random ~ 0 +- 500); HalfCheetah stands on its head within 0.3 rad of 1.25 on
// average (random ~ -1250).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "actors/env.h"
#include "deploy/run/run_config.h"
#include "learner/ppo_trainer.h"

namespace clrvis {
namespace {

void Report(double random, double trained) {
  ::testing::Test::RecordProperty("random_return", std::to_string(random));
  ::testing::Test::RecordProperty("trained_return", std::to_string(trained));
  std::printf("mean oracle return: random policy %.2f, trained policy %.2f\n", random, trained);
}

// mean oracle return of `episodes` full episodes, actions from act(obs, action)
template <typename Act>
double MeanReturn(const std::string& env_name, int episodes, uint64_t seed, Act&& act) {
  auto env = std::move(Env::Create(env_name)).value();
  std::vector<double> action(env->act_dim());
  double total = 0;
  for (int k = 0; k < episodes; ++k) {
    EXPECT_TRUE(env->Reset(seed + k).ok());
    StepResult r;
    do {
      act(env->obs(), action.data());
      EXPECT_TRUE(env->Step(action.data(), &r).ok());
      total += r.oracle_reward;
    } while (!r.truncated);
  }
  return total / episodes;
}

double RandomPolicyReturn(const std::string& env_name, int episodes) {
  std::mt19937_64 rng(123);
  std::uniform_real_distribution<double> u(-1, 1);
  const int act_dim = (*FindTask(env_name))->act_dim;
  return MeanReturn(env_name, episodes, 77, [&](const double*, double* action) {
    for (int j = 0; j < act_dim; ++j) action[j] = u(rng);
  });
}

double TrainedPolicyReturn(const std::string& env_name, int64_t steps, int episodes) {
  auto config = LoadShippedConfig(env_name);
  EXPECT_TRUE(config.ok()) << config.status().ToString();
  TrainerOptions options;
  options.env = env_name;
  options.seed = 1;
  options.ppo = config->ppo;
  options.total_steps = steps;
  OracleRewardSource reward(*FindTask(env_name));
  auto trainer = std::move(PpoTrainer::Create(options, EnvFactory(options.env), &reward)).value();
  UpdateLog log;
  while (!trainer->done()) EXPECT_TRUE(trainer->Iterate(&log).ok());
  return MeanReturn(env_name, episodes, 991,
                    [&](const double* obs, double* action) { trainer->MeanAction(obs, action); });
}

TEST(OracleLearningTest, ReacherReachesTheFixedTarget) {
  const double random = RandomPolicyReturn("reacher", 20);
  const double trained = TrainedPolicyReturn("reacher", 200000, 20);
  Report(random, trained);
  EXPECT_LT(random, -7.0);
  EXPECT_GT(trained, -3.0);
}

TEST(OracleLearningTest, SwimmerCurlsIntoAHorseshoe) {
  const double random = RandomPolicyReturn("swimmer", 5);
  const double trained = TrainedPolicyReturn("swimmer", 100000, 5);
  Report(random, trained);
  EXPECT_LT(random, 1000.0);
  EXPECT_GT(trained, 2000.0);
}

TEST(OracleLearningTest, HalfCheetahStandsOnItsHead) {
  const double random = RandomPolicyReturn("half_cheetah", 5);
  const double trained = TrainedPolicyReturn("half_cheetah", 300000, 5);
  Report(random, trained);
  EXPECT_LT(random, -700.0);
  EXPECT_GT(trained, -300.0);
}

}  // namespace
}  // namespace clrvis
