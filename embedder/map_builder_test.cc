// The map's blocks: both (the paper's), the image encoder's alone, the reward model's alone; the
// last maps its first round, which has no reward model yet, by the encoder.
#include "embedder/map_builder.h"

#include <gtest/gtest.h>

namespace clrvis {
namespace {

MapConfig TinyMap(bool contrastive, bool reward) {
  MapConfig config;
  config.encoder.steps = 2;
  config.encoder.channels = {4, 4, 8};
  config.encoder.embedding_dim = 8;
  config.encoder.batch_size = 10;
  config.tsne.perplexity = 5;
  config.tsne.iterations = 100;
  config.tsne.exaggeration_iterations = 50;
  config.pca_dim = 8;
  config.use_contrastive = contrastive;
  config.use_reward = reward;
  return config;
}

std::vector<Image> Frames(int n) {
  std::vector<Image> frames(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    Image& image = frames[static_cast<size_t>(k)];
    image.width = image.height = 100;
    image.rgb.resize(100 * 100 * 3);
    for (size_t i = 0; i < image.rgb.size(); ++i) {
      image.rgb[i] = static_cast<uint8_t>((i * 7 + static_cast<size_t>(k) * 131) % 251);
    }
  }
  return frames;
}

TEST(MapBuilderTest, EachBlockAloneOrBothAndTheRewardBlockAloneStartsFromTheEncoder) {
  const std::vector<Image> frames = Frames(20);
  Eigen::MatrixXd reward(3, 20);  // 3 dimensions of the reward model's embedding
  for (int i = 0; i < 20; ++i) reward.col(i) << i, 0.5 * i * i, -i;
  struct Case {
    bool contrastive, reward;
    Eigen::Index round0_cols, round1_cols;  // the joint embedding's width
  } cases[] = {{true, true, 8, 11}, {true, false, 8, 8}, {false, true, 8, 3}};
  std::vector<Eigen::MatrixXd> first_maps;
  for (const Case& c : cases) {
    MapBuilder builder(100, TinyMap(c.contrastive, c.reward), 7);
    auto round0 = builder.Build(0, frames, nullptr);  // no reward model yet
    ASSERT_TRUE(round0.ok()) << round0.status().ToString();
    EXPECT_EQ(round0->joint.cols(), c.round0_cols);
    first_maps.push_back(round0->xy);
    auto round1 = builder.Build(1, frames, &reward);
    ASSERT_TRUE(round1.ok()) << round1.status().ToString();
    EXPECT_EQ(round1->joint.cols(), c.round1_cols);
    EXPECT_EQ(round1->xy.rows(), 20);
  }
  // round 0 is the encoder's map whichever blocks were asked for
  EXPECT_EQ(first_maps[0], first_maps[1]);
  EXPECT_EQ(first_maps[0], first_maps[2]);
  MapBuilder neither(100, TinyMap(false, false), 7);
  EXPECT_FALSE(neither.Build(0, frames, nullptr).ok());
}

}  // namespace
}  // namespace clrvis
