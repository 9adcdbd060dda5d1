// The embedder's checkpoint: the last map and the builder, back as they were; a map of states
// without positions (a DRLHP run's) too, which a resumed embedder once refused.
#include "embedder/embedder_checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

namespace clrvis {
namespace {

TEST(EmbedderCheckpointTest, AMapWithAndWithoutPositionsComesBack) {
  const std::string path = ::testing::TempDir() + "/embedder_" + std::to_string(getpid()) + ".ckpt";
  MapConfig config;
  MapBuilder builder(16, config, 7);
  for (const std::vector<float>& xy : {std::vector<float>{0.5f, -1, 2, 3}, std::vector<float>{}}) {
    StateMap map;
    map.round = 3;
    map.reward_model_version = 4;
    map.state_ids = {11, 12};
    map.xy = xy;
    ASSERT_TRUE(SaveEmbedderCheckpoint(path, builder, map).ok());
    MapBuilder again(16, config, 7);
    auto back = LoadEmbedderCheckpoint(path, &again);
    ASSERT_TRUE(back.ok()) << back.status().ToString();
    ASSERT_TRUE(back->has_value());
    EXPECT_EQ((*back)->round, 3u);
    EXPECT_EQ((*back)->state_ids, map.state_ids);
    EXPECT_EQ((*back)->xy, xy);
  }
  // coordinates of the wrong count are still refused
  StateMap bad;
  bad.state_ids = {1, 2};
  bad.xy = {1, 2, 3};
  ASSERT_TRUE(SaveEmbedderCheckpoint(path, builder, bad).ok());
  MapBuilder again(16, config, 7);
  EXPECT_NE(LoadEmbedderCheckpoint(path, &again).status().message().find("3 coordinates"),
            std::string::npos);
  unlink(path.c_str());
}

}  // namespace
}  // namespace clrvis
