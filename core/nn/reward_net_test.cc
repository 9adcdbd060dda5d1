// RewardNet, the learned reward as the embedder receives it: built from valid weights of any
// shape, refusing implausible or inconsistent ones; its reward and embedding are the network's
// on the standardised state.
#include "core/nn/reward_net.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/nn/testing.h"

namespace clrvis {
namespace {

RewardNetWeights Weights() {
  RewardNetWeights w;
  w.version = 3;
  w.round = 1;
  w.spec = {4, {8, 6}, 1, nn::Activation::kRelu};
  const nn::MatX<double> p = nn::testing::Gaussian(w.spec.NumParams(), 1, 5, 0.5);
  for (Eigen::Index i = 0; i < p.rows(); ++i) w.params.push_back(static_cast<float>(p(i, 0)));
  w.input_mean = {1, 2, 3, 4};
  w.input_std = {0.5, 1, 2, 4};
  return w;
}

TEST(RewardNetTest, PredictsTheNetworkOfTheStandardisedState) {
  auto net = std::move(RewardNet::FromWeights(Weights())).value();
  EXPECT_EQ(net->embedding_dim(), 6);
  const nn::MatX<float> states = nn::testing::Gaussian(4, 5, 9, 2.0).cast<float>();
  nn::VecX<float> rewards;
  net->Predict(states, &rewards);
  nn::MatX<float> embedding;
  net->Embed(states, &embedding);
  ASSERT_EQ(embedding.rows(), 6);
  ASSERT_EQ(embedding.cols(), 5);
  // by hand: standardise, then the MLP over the same parameters
  const RewardNetWeights w = Weights();
  nn::MatX<float> x(4, 5);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 4; ++i) {
      x(i, j) = static_cast<float>((states(i, j) - w.input_mean[i]) / w.input_std[i]);
    }
  }
  nn::Mlp<float> mlp(w.spec);
  nn::MlpCache<float> cache;
  mlp.Forward(w.params.data(), x, &cache);
  for (int j = 0; j < 5; ++j) EXPECT_EQ(rewards(j), cache.z.back()(0, j));
  EXPECT_TRUE(embedding == mlp.Penultimate(cache));
  // its weights are the ones it was given
  const RewardNetWeights back = net->Weights(3, 1);
  EXPECT_EQ(back.params, w.params);
  EXPECT_EQ(back.input_std, w.input_std);
}

TEST(RewardNetTest, InvalidWeightsAreRefused) {
  RewardNetWeights w = Weights();
  w.params.pop_back();
  EXPECT_NE(RewardNet::FromWeights(w).status().message().find("wrong size"), std::string::npos);
  w = Weights();
  w.input_std[2] = 0;
  EXPECT_FALSE(RewardNet::FromWeights(w).ok());
  w = Weights();
  w.params[0] = NAN;
  EXPECT_NE(RewardNet::FromWeights(w).status().message().find("non-finite"), std::string::npos);
  w = Weights();
  w.spec.hidden = std::vector<int>(17, 4);
  EXPECT_NE(RewardNet::FromWeights(w).status().message().find("implausible"), std::string::npos);
  w = Weights();
  w.spec.hidden = {5000};
  EXPECT_FALSE(RewardNet::FromWeights(w).ok());
  // 16 layers of 4096 are 268M parameters (1 GiB of floats): refused on the shape alone,
  // whatever the params vector holds
  w = Weights();
  w.spec.hidden = std::vector<int>(16, 4096);
  EXPECT_NE(RewardNet::FromWeights(w).status().message().find("parameters: at most"),
            std::string::npos);
  // a net of another shape is left as it was
  RewardNet other(nn::MlpSpec{4, {8}, 1, nn::Activation::kRelu});
  const nn::VecX<float> before = other.params();
  EXPECT_FALSE(other.Load(Weights()).ok());
  EXPECT_TRUE(other.params() == before);
}

}  // namespace
}  // namespace clrvis
