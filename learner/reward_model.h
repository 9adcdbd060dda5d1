// RewardModel: the learned reward r(s), an MLP on the state vector (not the image), fitted
// with the Bradley-Terry cross-entropy of the paper's equations 1-2:
//   P(s0 > s1) = exp r(s0) / (exp r(s0) + exp r(s1)) = sigmoid(r(s0) - r(s1))
//   loss       = -mean(y log P + (1 - y) log(1 - P))      (y = 1, 0, or 0.5 for "equal")
// optionally with DRLHP's assumed rate of random responses mixed into P (random_response).
// Inputs are standardised with statistics fixed when training starts from the dataset's states
// (they travel with the weights). The network and its inference are a RewardNet
// (core/nn/reward_net.h), what the embedder receives; this class adds the loss, its gradient
// and Adam, and saves all of it into checkpoints. A batch's loss and gradient are computed in
// fixed shards of kShardPairs comparisons, on a ThreadPool if one is set, summed in shard order:
// the same bits with any number of threads. Not thread-safe; Predict/Embed use workspaces.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "core/binary_io.h"
#include "core/nn/mlp.h"
#include "core/nn/optim.h"
#include "core/nn/reward_net.h"
#include "core/status.h"

namespace clrvis {

class ThreadPool;
class YamlFields;

struct RewardModelConfig {
  std::vector<int> hidden = {256, 256};  // paper silent; a common choice for state rewards
  std::string activation = "relu";
  double learning_rate = 3e-4;  // paper, CLRVis and DRLHP tables
  int batch_size = 500;         // paper, CLRVis table ("reward batch size")
  // how long each fit trains: "steps" (the CLRVis table: initial_steps minibatches on the first
  // feedback, steps_per_round after each later one) or "epochs" (the DRLHP table: passes over
  // the comparisons, initial_epochs then epochs_per_round, each ceil(comparisons / batch)
  // minibatches)
  std::string schedule = "steps";
  int initial_steps = 2000;   // paper, CLRVis table: steps on the first ranking
  int steps_per_round = 500;  // paper, CLRVis table: steps after each later ranking
  int initial_epochs = 200;   // paper, DRLHP table ("initial reward training epochs")
  int epochs_per_round = 2;   // paper, DRLHP table ("reward training epochs")
  bool by_epochs() const { return schedule == "epochs"; }
  // Probability that a label is a coin flip, as DRLHP's model assumes (Christiano et al. 2017
  // use 0.1): P(s0 > s1) = random_response / 2 + (1 - random_response) sigmoid(r0 - r1). 0 is the
  // paper's plain Bradley-Terry model, which drives the many easy cluster pairs to a step
  // function (see results/README.md).
  double random_response = 0;
  // members of the reward model (learner/reward_ensemble.h): 1, the paper's single model; more,
  // each fitted on its own bootstrap of the comparisons, for DRLHP's query selection by their
  // disagreement (labeler.drlhp.query_selection: disagreement, Christiano et al. use 3)
  int ensemble = 1;
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, RewardModelConfig* out);

// A batch of comparisons: columns of first and second states, and P(first > second).
struct PairBatch {
  nn::MatX<float> first, second;  // obs_dim x B, raw states
  nn::VecX<float> preference;     // B
};

class RewardModel {
 public:
  RewardModel(int obs_dim, const RewardModelConfig& config, uint64_t seed);

  // Computes a batch's shards on `pool` (null: on the calling thread); the results are the same.
  void set_pool(ThreadPool* pool) { pool_ = pool; }
  static constexpr int kShardPairs = 50;

  // Fixes the input standardisation (std floored at 1e-3) from states (obs_dim x N).
  void SetInputStatistics(const Eigen::MatrixXd& states) { net_.SetInputStatistics(states); }

  // r(s) for each column of raw states (obs_dim x B).
  void Predict(const nn::MatX<float>& states, nn::VecX<float>* rewards) {
    net_.Predict(states, rewards);
  }
  // Penultimate-layer activations (hidden.back() x B).
  void Embed(const nn::MatX<float>& states, nn::MatX<float>* embedding) {
    net_.Embed(states, embedding);
  }

  // Loss and its gradient (added to grad) on a batch, without changing the parameters.
  double LossAndGradient(const float* params, const PairBatch& batch, float* grad);
  // One Adam step on a batch; returns the loss before the step.
  double TrainStep(const PairBatch& batch);

  // What the embedder receives: the network, its parameters and input statistics.
  RewardNetWeights Weights(uint64_t version, uint32_t round) const {
    return net_.Weights(version, round);
  }
  // Replaces weights and statistics from weights of the same shape, or changes nothing.
  Status Load(const RewardNetWeights& weights) { return net_.Load(weights); }

  // Everything a resumed fit needs (parameters, Adam, input statistics), as one part of a
  // larger checkpoint; a bad part changes nothing.
  void SaveTo(BinaryWriter* out) const;
  Status LoadFrom(BinaryReader* in);

  int obs_dim() const { return net_.obs_dim(); }
  int embedding_dim() const { return net_.embedding_dim(); }
  const nn::MlpSpec& spec() const { return net_.spec(); }
  nn::VecX<float>& params() { return net_.params(); }
  const nn::VecX<float>& params() const { return net_.params(); }
  nn::Adam<float>& adam() { return adam_; }
  const Eigen::VectorXd& input_mean() const { return net_.input_mean(); }
  const Eigen::VectorXd& input_std() const { return net_.input_std(); }

 private:
  RewardNet net_;
  double random_response_;
  // one shard of a batch: its loss and gradient, and the workspaces that give them
  struct Shard {
    double loss = 0;
    nn::VecX<float> grad;
    nn::MlpCache<float> cache0, cache1;
    nn::MatX<float> x0, x1, d0, d1;
  };
  void ShardLossAndGradient(const float* params, const PairBatch& batch, Eigen::Index begin,
                            Eigen::Index end, Shard* shard) const;

  nn::VecX<float> grad_;
  nn::Adam<float> adam_;
  ThreadPool* pool_ = nullptr;
  std::vector<Shard> shards_;
};

}  // namespace clrvis
