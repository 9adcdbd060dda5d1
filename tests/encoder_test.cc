// The contrastive encoder learns: after training on frames of two visibly different states,
// crops of the same state embed closer together than crops of the other state.
#include "embedder/encoder.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "actors/renderer.h"
#include "core/thread_pool.h"

namespace clrvis {
namespace {

// frames of Reacher in two poses (arm stretched right, arm folded up), slightly jittered
std::vector<Image> TwoStates(int per_state, std::vector<int>* labels) {
  auto env = std::move(Env::Create("reacher")).value();
  auto renderer = std::move(Renderer::Create(env->model(), 100, 100, env->spec().camera)).value();
  std::vector<Image> frames;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> jitter(0.0, 0.03);
  for (int state = 0; state < 2; ++state) {
    for (int k = 0; k < per_state; ++k) {
      const double qpos[4] = {(state == 0 ? 0.0 : 1.6) + jitter(rng),
                              (state == 0 ? 0.0 : 2.2) + jitter(rng), kReacherGoalX, kReacherGoalY};
      const double qvel[4] = {0, 0, 0, 0};
      EXPECT_TRUE(env->SetState(qpos, qvel).ok());
      Image image;
      EXPECT_TRUE(renderer->Render(env->data(), &image).ok());
      frames.push_back(image);
      labels->push_back(state);
    }
  }
  return frames;
}

double Cosine(const nn::MatX<float>& e, int i, int j) {
  return e.col(i).dot(e.col(j)) / (e.col(i).norm() * e.col(j).norm());
}

// mean same-state cosine minus mean cross-state cosine of the embeddings
double Margin(const nn::MatX<float>& e, const std::vector<int>& labels) {
  double same = 0, cross = 0;
  int ns = 0, nc = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    for (size_t j = i + 1; j < labels.size(); ++j) {
      const double c = Cosine(e, static_cast<int>(i), static_cast<int>(j));
      if (labels[i] == labels[j]) {
        same += c;
        ++ns;
      } else {
        cross += c;
        ++nc;
      }
    }
  }
  return same / ns - cross / nc;
}

TEST(EncoderTest, SameStateCropsEmbedCloserAfterTraining) {
  std::vector<int> labels;
  const std::vector<Image> frames = TwoStates(12, &labels);
  EncoderConfig config;
  config.crop = 76;
  config.channels = {16, 16, 32};
  config.embedding_dim = 64;
  config.batch_size = 16;
  config.learning_rate = 1e-3;  // the paper's 5e-5 is for thousands of frames and many rounds
  ASSERT_TRUE(config.Validate("test", 100).ok());
  ContrastiveEncoder encoder(100, config, 3);
  nn::MatX<float> before;
  ASSERT_TRUE(encoder.Embed(frames, &before).ok());
  std::mt19937_64 rng(4);
  auto stats = encoder.Train(frames, 60, &rng);
  ASSERT_TRUE(stats.ok()) << stats.status().ToString();
  EXPECT_LT(stats->last_loss, stats->first_loss);
  nn::MatX<float> e;
  ASSERT_TRUE(encoder.Embed(frames, &e).ok());
  ASSERT_EQ(e.rows(), 64);
  ASSERT_EQ(e.cols(), 24);
  const double trained = Margin(e, labels), untrained = Margin(before, labels);
  std::printf("same-state minus cross-state cosine: %.3f untrained, %.3f trained\n", untrained,
              trained);
  EXPECT_GT(trained, 0.1);
  EXPECT_GT(trained, untrained);  // the training, not the architecture alone, separates them
  // every frame's nearest other frame shows the same state
  for (int i = 0; i < 24; ++i) {
    int best = -1;
    double best_c = -2;
    for (int j = 0; j < 24; ++j) {
      if (j != i && Cosine(e, i, j) > best_c) {
        best_c = Cosine(e, i, j);
        best = j;
      }
    }
    EXPECT_EQ(labels[best], labels[i]) << "frame " << i;
  }
}

// The batch's shards, the head's row blocks and Adam's pieces on 1, 2 or 3 threads train the
// same parameters and embed the same features, bit for bit (repeatable runs on any machine).
TEST(EncoderTest, TrainingIsTheSameBitsOnAnyNumberOfThreads) {
  std::vector<int> labels;
  const std::vector<Image> frames = TwoStates(14, &labels);
  EncoderConfig config;
  config.channels = {8, 8, 16};
  config.embedding_dim = 96;  // two of the head's 64-row blocks, the second short
  config.batch_size = 13;     // 26 crops: shards of 10, 10 and 6
  std::vector<std::vector<uint8_t>> saved;
  std::vector<nn::MatX<float>> embedded;
  for (int threads : {0, 1, 2, 3}) {  // 0: no pool at all
    ThreadPool pool(std::max(threads, 1));
    ContrastiveEncoder encoder(100, config, 3);
    if (threads > 0) encoder.set_pool(&pool);
    std::mt19937_64 rng(4);
    ASSERT_TRUE(encoder.Train(frames, 3, &rng).ok());
    BinaryWriter out;
    encoder.SaveTo(&out);
    saved.push_back(out.bytes());
    embedded.emplace_back();
    ASSERT_TRUE(encoder.Embed(frames, &embedded.back()).ok());
  }
  for (size_t k = 1; k < saved.size(); ++k) {
    EXPECT_TRUE(saved[k] == saved[0]) << "training " << k;
    EXPECT_EQ(
        std::memcmp(embedded[k].data(), embedded[0].data(), sizeof(float) * embedded[0].size()), 0)
        << "embedding " << k;
  }
}

TEST(EncoderTest, BadInputIsRefused) {
  EncoderConfig config;
  EXPECT_FALSE(config.Validate("f", 64).ok());  // crop 84 > 64
  config.channels = {8, 8, 8, 8, 8, 8, 8};
  EXPECT_FALSE(config.Validate("f", 100).ok());  // shrinks to nothing
  EncoderConfig small;
  small.crop = 40;
  small.channels = {4};
  small.embedding_dim = 8;
  ContrastiveEncoder encoder(100, small, 1);
  std::mt19937_64 rng(1);
  Image wrong;
  wrong.width = wrong.height = 50;
  wrong.rgb.assign(50 * 50 * 3, 0);
  EXPECT_FALSE(encoder.Train({wrong, wrong}, 1, &rng).ok());
  nn::MatX<float> e;
  EXPECT_FALSE(encoder.Embed({wrong}, &e).ok());
}

// encoder.later_steps: the steps of every round after round 0 (-1, the default: encoder.steps)
TEST(EncoderTest, LaterStepsAreThoseOfEveryRoundAfterTheFirst) {
  EncoderConfig config;
  EXPECT_EQ(config.StepsOf(0), 100);
  EXPECT_EQ(config.StepsOf(5), 100);
  config.later_steps = 25;
  EXPECT_EQ(config.StepsOf(0), 100);
  EXPECT_EQ(config.StepsOf(1), 25);
  EXPECT_EQ(config.StepsOf(7), 25);
  EXPECT_TRUE(config.Validate("f", 100).ok());
  config.later_steps = -2;
  const Status bad = config.Validate("f", 100);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.message().find("encoder.later_steps"), std::string::npos) << bad.ToString();
}

}  // namespace
}  // namespace clrvis
