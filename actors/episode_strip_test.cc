// RenderEpisodeStrip: one mean-action episode of a policy, frames side by side with white gaps,
// its oracle return the sum of the step rewards, the same for the same seed.
#include "actors/episode_strip.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

PolicySnapshot ReacherPolicy(float weight) {
  PolicySnapshot s;
  s.version = 1;
  s.env = "reacher";
  s.obs_dim = 11;
  s.act_dim = 2;
  s.hidden = {8};
  s.normalize_obs = false;
  s.params.assign(static_cast<size_t>(s.ActorSpec().NumParams() + 2), weight);
  return s;
}

TEST(EpisodeStripTest, AnEpisodeOfThePolicyInFramesSideBySide) {
  auto env = std::move(Env::Create("reacher", "")).value();
  auto renderer = std::move(Renderer::Create(env->model(), 64, 48, env->spec().camera)).value();
  SnapshotPolicy policy(ReacherPolicy(0.1f));
  auto strip = RenderEpisodeStrip(env.get(), renderer.get(), &policy, 5, 7);
  ASSERT_TRUE(strip.ok()) << strip.status().message();
  EXPECT_EQ(strip->steps, env->spec().episode_length);
  EXPECT_EQ(strip->strip.width, 5 * 64 + 4 * 4);
  EXPECT_EQ(strip->strip.height, 48);
  // the gap between frames 0 and 1 is white; the frames are not
  for (int y = 0; y < 48; ++y) EXPECT_EQ(strip->strip.at(64 + 1, y, 0), 255);
  bool dark = false;
  for (int x = 0; x < 64 && !dark; ++x) dark = strip->strip.at(x, 24, 1) < 200;
  EXPECT_TRUE(dark);
  // the return is the episode's: the same seed, the same strip and return; another policy,
  // another return
  auto again = RenderEpisodeStrip(env.get(), renderer.get(), &policy, 5, 7);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->strip.rgb, strip->strip.rgb);
  EXPECT_EQ(again->oracle_return, strip->oracle_return);
  SnapshotPolicy other(ReacherPolicy(-0.3f));
  EXPECT_NE(RenderEpisodeStrip(env.get(), renderer.get(), &other, 5, 7)->oracle_return,
            strip->oracle_return);
  EXPECT_LT(strip->oracle_return, 0.0);  // Reacher's reward is a negative distance and cost
  // bad requests
  EXPECT_FALSE(RenderEpisodeStrip(env.get(), renderer.get(), &policy, 0, 7).ok());
  PolicySnapshot swimmer = ReacherPolicy(0.1f);
  swimmer.obs_dim = 8;
  swimmer.env = "swimmer";
  SnapshotPolicy wrong(swimmer);
  EXPECT_FALSE(RenderEpisodeStrip(env.get(), renderer.get(), &wrong, 5, 7).ok());
}

}  // namespace
}  // namespace clrvis
