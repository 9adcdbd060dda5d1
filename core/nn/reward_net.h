// RewardNet: the learned reward r(s) as it travels from the learner to the embedder: an MLP on
// the standardised state vector (the state, not the image), and its inference: r(s) and the
// penultimate-layer embedding the embedder joins to the image features. The learner's
// RewardModel (learner/reward_model.h) trains one; RewardNetWeights is what RewardModelWeights
// carries (core/dds/weights_msg.h converts). Not thread-safe: Predict/Embed use workspaces.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/nn/mlp.h"
#include "core/status.h"

namespace clrvis {

struct RewardNetWeights {
  uint64_t version = 0;
  uint32_t round = 0;                         // the feedback round the model was fitted after
  nn::MlpSpec spec;                           // input obs_dim, output 1
  std::vector<double> input_mean, input_std;  // the net sees (state - mean) / std
  std::vector<float> params;
  // an ensemble's other members (learner/reward_ensemble.h), params.size() floats each, one
  // after the other; empty for a single model. They share the shape and input statistics.
  std::vector<float> member_params;
  static constexpr int kMaxMembers = 16;

  // A plausible shape (at most 16 hidden layers of 1..4096, one output), vectors of the sizes
  // it needs (at most kMaxMembers members), finite weights and statistics, std > 0. Says what
  // is wrong.
  Status Validate() const;
  int members() const {
    return params.empty() ? 1 : 1 + static_cast<int>(member_params.size() / params.size());
  }
  // Member k's weights alone (k = 0: params), without the other members.
  RewardNetWeights Member(int k) const;
};

class RewardNet {
 public:
  // Zero parameters, mean 0 and std 1 (the caller initialises or loads them).
  explicit RewardNet(nn::MlpSpec spec);
  // A net of the weights' own shape, or the reason they are not valid.
  static StatusOr<std::unique_ptr<RewardNet>> FromWeights(const RewardNetWeights& weights);

  // Replaces parameters and statistics from weights of this net's shape, or changes nothing.
  Status Load(const RewardNetWeights& weights);
  RewardNetWeights Weights(uint64_t version, uint32_t round) const;

  // Fixes the input standardisation (std floored at 1e-3) from states (obs_dim x N).
  void SetInputStatistics(const Eigen::MatrixXd& states);
  // (raw - mean) / std, column by column.
  void Standardise(const Eigen::Ref<const nn::MatX<float>>& raw, nn::MatX<float>* out) const;

  // r(s) for each column of raw states (obs_dim x B).
  void Predict(const nn::MatX<float>& states, nn::VecX<float>* rewards);
  // Penultimate-layer activations (hidden.back() x B); the standardised input if there is no
  // hidden layer.
  void Embed(const nn::MatX<float>& states, nn::MatX<float>* embedding);

  const nn::MlpSpec& spec() const { return mlp_.spec(); }
  const nn::Mlp<float>& mlp() const { return mlp_; }
  int obs_dim() const { return mlp_.spec().input; }
  int embedding_dim() const;
  nn::VecX<float>& params() { return params_; }
  const nn::VecX<float>& params() const { return params_; }
  const Eigen::VectorXd& input_mean() const { return mean_; }
  const Eigen::VectorXd& input_std() const { return std_; }

 private:
  nn::Mlp<float> mlp_;
  nn::VecX<float> params_;
  Eigen::VectorXd mean_, std_;
  nn::MlpCache<float> cache_;
  nn::MatX<float> x_;
};

}  // namespace clrvis
