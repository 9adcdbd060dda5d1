// StateSampler: which requests it takes (its own, newer ones; a request of a newer round drops
// the last one's), the states of its share with ids of core/sampling.h's layout, rendered and
// with their oracle rewards, and the same frames for the same request.
#include "actors/state_sampler.h"

#include <gtest/gtest.h>

#include <set>

#include "core/image.h"

namespace clrvis {
namespace {

PolicySnapshot SmallPolicy() {
  PolicySnapshot s;
  s.version = 4;
  s.env = "reacher";
  s.obs_dim = 11;
  s.act_dim = 2;
  s.hidden = {8};
  s.normalize_obs = false;
  s.params.assign(static_cast<size_t>(s.ActorSpec().NumParams() + 2), 0.1f);
  return s;
}

std::unique_ptr<StateSampler> Sampler(const std::string& id) {
  return std::move(StateSampler::Create("reacher", "", RenderConfig{}, id)).value();
}

SampleRequest Request(uint32_t round, uint64_t first_id, uint32_t wanted) {
  SampleRequest r;
  r.round = round;
  r.states_wanted = wanted;
  r.policy_version = 4;
  r.seed = 21;
  r.states_per_episode = 10;
  r.actor_ids = {"actor-0", "actor-1"};
  r.first_state_id = first_id;
  return r;
}

TEST(StateSamplerTest, TakesItsOwnNewerRequests) {
  auto s = Sampler("actor-1");
  using O = StateSampler::Offered;
  EXPECT_EQ(s->Offer(Request(0, 100, 20)), O::kQueued);
  EXPECT_EQ(s->Offer(Request(0, 100, 20)), O::kOld);  // repeated
  SampleRequest other = Request(0, 200, 20);
  other.actor_ids = {"actor-0"};
  EXPECT_EQ(s->Offer(other), O::kNotOurs);
  SampleRequest empty = Request(0, 300, 0);
  EXPECT_EQ(s->Offer(empty), O::kInvalid);
  // more states of the same round wait for the current request
  EXPECT_EQ(s->Offer(Request(0, 400, 6)), O::kQueued);
  EXPECT_EQ(s->current()->first_state_id, 100u);
  // a newer round drops both
  EXPECT_EQ(s->Offer(Request(1, 500, 20)), O::kQueued);
  EXPECT_EQ(s->current()->first_state_id, 500u);
  EXPECT_EQ(s->Offer(Request(0, 600, 20)), O::kOld);
  EXPECT_EQ(s->last_round(), 1);
}

TEST(StateSamplerTest, SamplesItsShareWithLayoutIds) {
  auto s = Sampler("actor-1");
  SnapshotPolicy policy(SmallPolicy());
  const uint64_t first = uint64_t{2} << 40;
  ASSERT_EQ(s->Offer(Request(2, first, 25)), StateSampler::Offered::kQueued);
  std::vector<LabelFrame> frames;
  const auto sink = [&](const LabelFrame& f) {
    frames.push_back(f);
    return Status::Ok();
  };
  int episodes = 0;
  while (s->current() != nullptr) {
    ASSERT_TRUE(*s->SampleEpisode(&policy, sink));
    ++episodes;
  }
  EXPECT_FALSE(*s->SampleEpisode(&policy, sink));  // done
  ASSERT_EQ(frames.size(), 12u);                   // position 1 of 2 actors: 25 / 2
  EXPECT_EQ(episodes, 2);                          // 10 states an episode
  const TaskSpec& task = **FindTask("reacher");
  std::set<uint64_t> ids;
  for (size_t k = 0; k < frames.size(); ++k) {
    const LabelFrame& f = frames[k];
    EXPECT_EQ(f.round, 2u);
    EXPECT_EQ(f.state_id, StateId(first, 1, static_cast<int>(k)));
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

TEST(StateSamplerTest, TheSameRequestGivesTheSameFrames) {
  std::vector<LabelFrame> a, b;
  for (auto* out : {&a, &b}) {
    auto s = Sampler("actor-0");
    SnapshotPolicy policy(SmallPolicy());
    s->Offer(Request(0, 0, 10));
    ASSERT_TRUE(*s->SampleEpisode(&policy, [out](const LabelFrame& f) {
      out->push_back(f);
      return Status::Ok();
    }));
  }
  ASSERT_EQ(a.size(), 5u);
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].state, b[k].state);
    EXPECT_EQ(a[k].image_png, b[k].image_png);
  }
}

}  // namespace
}  // namespace clrvis
