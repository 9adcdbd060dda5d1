// The per-step path of a rollout, as the actors run it, allocates nothing once set up.
// malloc is interposed in this test binary to count every allocation of the process.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "actors/rollout_worker.h"
#include "core/nn/policy_snapshot.h"
#include "core/nn/running_stats.h"
#include "learner/actor_critic.h"
#include "learner/ppo_state.h"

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

// the actors' rollout step (actors/rollout_worker.h) as a run runs it: policy forward pass,
// sampling and log-probability, env step, episode resets, chunks filled and handed out
TEST(NoAllocTest, RolloutWorkerStepAllocatesNothing) {
  for (const char* name : {"reacher", "half_cheetah"}) {
    SCOPED_TRACE(name);
    RolloutWorkerOptions o;
    o.env = name;
    o.max_chunk_steps = 64;  // chunks are handed out inside the measured steps
    auto worker = std::move(RolloutWorker::Create(o)).value();
    const TaskSpec& task = **FindTask(name);
    ActorCritic<float> agent(task.obs_dim, task.act_dim, {64, 64}, nn::Activation::kTanh);
    nn::VecX<float> params(agent.NumParams());
    std::mt19937_64 rng(1);
    agent.Init(0.0, &rng, params.data());
    PpoConfig ppo;
    ObsNormalizer norm(task.obs_dim);
    SnapshotPolicy policy(MakePolicySnapshot(1, name, agent, ppo, norm, params.data()));
    uint64_t sent = 0;
    const RolloutWorker::ChunkSink sink = [&sent](const RolloutChunk& c) {
      sent += static_cast<uint64_t>(c.steps);
      return Status::Ok();
    };
    ASSERT_TRUE(worker
                    ->SetWork(1, 5,
                              {{0, o.actor_id, 100000, FreshSlot(0)},
                               {1, o.actor_id, 100000, FreshSlot(1)}})
                    .ok());
    ASSERT_TRUE(worker->Step(&policy, 64, sink).ok());  // set-up: workspaces take their sizes
    allocations = 0;
    counting = true;
    for (int t = 0; t < 20; ++t) {
      if (!worker->Step(&policy, 50, sink).ok()) break;
    }
    counting = false;
    EXPECT_EQ(allocations.load(), 0);
    EXPECT_EQ(worker->steps(), 64u + 20 * 50);
    EXPECT_GT(sent, 64u);  // chunks went out while counting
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
