// StateSampler: which requests it takes (its own, newer ones; a request of a newer round drops
// the last one's), the states of its share with ids of core/sampling.h's layout, rendered and
// with their oracle rewards, and the same frames for the same request.
#include "actors/state_sampler.h"

#include <gtest/gtest.h>

#include <set>

#include "actors/small_policy_test_util.h"
#include "core/image.h"

namespace clrvis {
namespace {

PolicySnapshot SmallPolicy() { return SmallReacherPolicy(4); }

std::unique_ptr<StateSampler> Sampler(const std::string& id) {
  return std::move(StateSampler::Create("reacher", "", RenderConfig{}, id)).value();
}

// request `number` of round `round`: `wanted` states from `slots` slots dealt to actor-0 and
// actor-1 in turn (slot k to actor-(k % 2)) unless `work` says otherwise
SampleRequest Request(uint32_t round, uint64_t number, uint32_t wanted, uint32_t slots = 2,
                      std::vector<SampleWork> work = {}) {
  SampleRequest r;
  r.round = round;
  r.request = number;
  r.states_wanted = wanted;
  r.slots = slots;
  r.policy_version = 4;
  r.seed = 21;
  r.states_per_episode = 10;
  if (work.empty()) {
    for (uint32_t k = 0; k < slots; ++k) work.push_back({k, "actor-" + std::to_string(k % 2)});
  }
  r.work = work;
  return r;
}

// Samples everything queued with `snapshot`; the frames.
std::vector<LabelFrame> SampleAll(StateSampler* s, const PolicySnapshot& snapshot = SmallPolicy()) {
  SnapshotPolicy policy(snapshot);
  std::vector<LabelFrame> frames;
  while (s->current() != nullptr) {
    EXPECT_TRUE(*s->SampleEpisode(&policy, [&](const LabelFrame& f) {
      frames.push_back(f);
      return Status::Ok();
    }));
  }
  return frames;
}

TEST(StateSamplerTest, TakesItsOwnNewerRequests) {
  auto s = Sampler("actor-1");
  using O = StateSampler::Offered;
  EXPECT_EQ(s->Offer(Request(0, 10, 20, 4)), O::kQueued);  // slots 1 and 3
  EXPECT_EQ(s->Offer(Request(0, 10, 20, 4)), O::kOld);     // repeated
  EXPECT_EQ(s->Offer(Request(0, 11, 20, 4, {{0, "actor-0"}})), O::kNotOurs);
  EXPECT_EQ(s->Offer(Request(0, 12, 0, 4)), O::kInvalid);                     // no states
  EXPECT_EQ(s->Offer(Request(0, 13, 20, 0, {{0, "actor-1"}})), O::kInvalid);  // no slots
  // a later request of the round gives it a lost actor's slot: after its own
  EXPECT_EQ(s->Offer(Request(0, 14, 20, 4, {{2, "actor-1"}, {3, "actor-1"}})), O::kQueued);
  EXPECT_EQ(s->current()->request, 10u);
  // a newer round drops the rest
  EXPECT_EQ(s->Offer(Request(1, 15, 20, 4)), O::kQueued);
  EXPECT_EQ(s->current()->round, 1u);
  EXPECT_EQ(s->Offer(Request(0, 16, 20, 4)), O::kOld);
  EXPECT_EQ(s->last_round(), 1);
}

TEST(StateSamplerTest, SamplesItsSlotsWithLayoutIds) {
  auto s = Sampler("actor-1");
  ASSERT_EQ(s->Offer(Request(2, 1, 25)), StateSampler::Offered::kQueued);
  const std::vector<LabelFrame> frames = SampleAll(s.get());
  SnapshotPolicy policy(SmallPolicy());
  EXPECT_FALSE(*s->SampleEpisode(&policy, [](const LabelFrame&) { return Status::Ok(); }));
  ASSERT_EQ(frames.size(), 12u);  // slot 1 of 2: 25 / 2 (slot 0 has the odd one)
  const TaskSpec& task = **FindTask("reacher");
  std::set<uint64_t> ids;
  for (size_t k = 0; k < frames.size(); ++k) {
    const LabelFrame& f = frames[k];
    EXPECT_EQ(f.round, 2u);
    EXPECT_EQ(f.state_id, StateId(2, 1, static_cast<uint32_t>(k)));
    EXPECT_EQ(f.actor_id, "actor-1");
    ASSERT_EQ(f.state.size(), 11u);
    std::vector<double> obs(f.state.begin(), f.state.end());
    EXPECT_NEAR(f.oracle_reward, task.oracle_reward(obs.data()), 1e-5);
    auto image = DecodePng(f.image_png);
    ASSERT_TRUE(image.ok());
    EXPECT_EQ(image->width, 100);
    ids.insert(f.state_id);
  }
  EXPECT_EQ(ids.size(), frames.size());
  EXPECT_EQ(s->frames(), 12u);
}

// A slot's states are the slot's, not the sampler's: the same slot sampled by another actor,
// in another request, gives the same frames with the same ids; another slot gives others.
TEST(StateSamplerTest, ASlotGivesTheSameFramesWhoeverSamplesIt) {
  auto first = Sampler("actor-0");
  first->Offer(Request(0, 1, 40, 4, {{2, "actor-0"}}));
  const std::vector<LabelFrame> a = SampleAll(first.get());
  auto second = Sampler("actor-1");
  second->Offer(Request(0, 7, 40, 4, {{1, "actor-1"}, {2, "actor-1"}}));
  std::vector<LabelFrame> b = SampleAll(second.get());
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(b.size(), 20u);
  const std::vector<LabelFrame> other(b.begin(), b.begin() + 10);  // slot 1's
  b.erase(b.begin(), b.begin() + 10);
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].state_id, b[k].state_id);
    EXPECT_EQ(a[k].state, b[k].state);
    EXPECT_EQ(a[k].image_png, b[k].image_png);
    EXPECT_EQ(a[k].oracle_reward, b[k].oracle_reward);
  }
  EXPECT_NE(a[0].state, other[0].state);
  // given again (a resumed learner asking the round again), a slot is sampled again, the same
  second->Offer(Request(0, 8, 40, 4, {{2, "actor-1"}}));
  const std::vector<LabelFrame> again = SampleAll(second.get());
  ASSERT_EQ(again.size(), 10u);
  EXPECT_EQ(again[3].state, a[3].state);
}

// A random-policy request (DRLHP's first round) takes no action from the policy: two very
// different policies give the same frames; a mixed request's frames depend on the policy.
TEST(StateSamplerTest, ARandomPolicyRequestIgnoresThePolicy) {
  PolicySnapshot other = SmallPolicy();
  for (float& p : other.params) p = -0.7f;
  auto frames_of = [&](const PolicySnapshot& snapshot, bool random) {
    auto s = Sampler("actor-0");
    SampleRequest r = Request(0, 1, 20, 1, {{0, "actor-0"}});
    r.mixed_policy = true;
    r.random_policy = random;
    EXPECT_EQ(s->Offer(r), StateSampler::Offered::kQueued);
    return SampleAll(s.get(), snapshot);
  };
  const auto a = frames_of(SmallPolicy(), true), b = frames_of(other, true);
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].state, b[k].state) << k;
  const auto c = frames_of(SmallPolicy(), false), d = frames_of(other, false);
  bool differ = false;
  for (size_t k = 0; k < c.size(); ++k) differ = differ || c[k].state != d[k].state;
  EXPECT_TRUE(differ);
}

}  // namespace
}  // namespace clrvis
