// The per-step path of a rollout (policy and value forward passes, sampling, log-probability,
// env step, observation normalisation, reward and its scaling) allocates nothing once set up.
// malloc is interposed in this test binary to count every allocation of the process.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "actors/env.h"
#include "learner/actor_critic.h"
#include "learner/reward_source.h"
#include "learner/running_stats.h"

extern "C" void* __libc_malloc(size_t size);
extern "C" void* __libc_calloc(size_t n, size_t size);
extern "C" void* __libc_realloc(void* p, size_t size);
extern "C" void* __libc_memalign(size_t alignment, size_t size);

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void Count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
}
}  // namespace

extern "C" {
void* malloc(size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) {
  Count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  Count();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
}

namespace clrvis {
namespace {

TEST(NoAllocTest, RolloutStepAllocatesNothing) {
  for (const char* name : {"reacher", "half_cheetah"}) {
    SCOPED_TRACE(name);
    auto env = std::move(Env::Create(name)).value();
    const int n = 4, obs_dim = env->obs_dim(), act_dim = env->act_dim();
    ActorCritic<float> agent(obs_dim, act_dim, {64, 64}, nn::Activation::kTanh);
    nn::VecX<float> params(agent.NumParams());
    std::mt19937_64 rng(1);
    agent.Init(0.0, &rng, params.data());
    ObsNormalizer norm(obs_dim);
    RewardScaler scaler(n, 0.99);
    OracleRewardSource reward(&env->spec());
    nn::MlpCache<float> actor_cache, critic_cache;
    nn::MatX<float> obs = nn::MatX<float>::Zero(obs_dim, n), actions;
    nn::VecX<float> logp;
    Eigen::MatrixXd next_raw(obs_dim, n);
    Eigen::VectorXd rewards(n);
    std::vector<double> action(act_dim);
    ASSERT_TRUE(env->Reset(0).ok());
    const auto log_std = agent.LogStd(params.data());

    auto step = [&] {
      agent.actor().Forward(params.data(), obs, &actor_cache);
      nn::GaussianSample<float>(actor_cache.z.back(), log_std, &rng, &actions);
      nn::GaussianLogProb<float>(actor_cache.z.back(), log_std, actions, &logp);
      agent.critic().Forward(params.data() + agent.CriticOffset(), obs, &critic_cache);
      for (int e = 0; e < n; ++e) {
        for (int j = 0; j < act_dim; ++j) action[j] = actions(j, e);
        StepResult r;
        ASSERT_TRUE(env->Step(action.data(), &r).ok());
        if (r.truncated) {
          ASSERT_TRUE(env->Reset().ok());
        }
        next_raw.col(e) = Eigen::Map<const Eigen::VectorXd>(env->obs(), obs_dim);
      }
      reward.Rewards(next_raw, &rewards);
      for (int e = 0; e < n; ++e) {
        scaler.Scale(e, rewards(e), false);
        norm.Update(next_raw.col(e).data());
        norm.Normalize(next_raw.col(e).data(), obs.col(e).data());
      }
    };
    step();  // set-up: workspaces take their sizes
    allocations = 0;
    counting = true;
    for (int t = 0; t < 200; ++t) step();
    counting = false;
    EXPECT_EQ(allocations.load(), 0);
  }
}

// the counter works: an allocation is seen
TEST(NoAllocTest, CounterSeesAnAllocation) {
  allocations = 0;
  counting = true;
  void* p = std::malloc(100);
  counting = false;
  std::free(p);
  EXPECT_EQ(allocations.load(), 1);
}

}  // namespace
}  // namespace clrvis
