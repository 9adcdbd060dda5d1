// MapBuilder: one round of the embedder: the round's frames and (once a reward model exists)
// the reward model's penultimate embedding of their states -> the 2-D map a person labels on.
//   1. train the contrastive encoder on this round's frames (continuing from the last round:
//      fine-tuning; `fresh_encoder` restarts it), embed every frame's centre crop;
//   2. joint embedding: each block (contrastive, reward) centred and scaled so that its total
//      variance (sum over its dimensions) is 1, so neither drowns the other whatever its width
//      or units, then concatenated;
//   3. PCA to 50 dimensions (paper), t-SNE to 2-D (perplexity 30).
// A round's map is a function of the encoder as the last round left it, the round's frames (in
// the order given: the embedder gives them by state id), the reward embedding and the round's
// own random stream (SeedOf(seed, "map", {round})); SaveTo/LoadFrom keep the encoder between
// processes, so a restarted embedder builds the maps one that never stopped would. The
// encoder runs on `pool` if given, with the same results (embedder/encoder.h). Not thread-safe.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "core/binary_io.h"
#include "embedder/encoder.h"
#include "embedder/tsne.h"

namespace clrvis {

class ThreadPool;

struct MapConfig {
  EncoderConfig encoder;
  TsneConfig tsne;
  int pca_dim = 50;            // paper
  bool fresh_encoder = false;  // true: a new encoder every round instead of fine-tuning
  // the blocks of the joint embedding, for ablations (embedder.blocks, bench/embedder_bench);
  // the reward block alone maps its first round, which has no reward model yet, by the encoder
  bool use_contrastive = true;
  bool use_reward = true;
};

struct MapTimings {
  double train = 0, embed = 0, pca = 0, tsne = 0;
};

struct MapResult {
  Eigen::MatrixXd xy;     // N x 2
  Eigen::MatrixXd joint;  // N x (contrastive + reward dims), before PCA
  EncoderTrainStats encoder;
  double kl_divergence = 0;
  MapTimings seconds;
};

// How far the map being built is, for the embedder's status thread to read.
struct MapProgress {
  enum Phase : int { kIdle, kTraining, kEmbedding, kTsne };
  std::atomic<int> phase{kIdle};
  std::atomic<int> train_step{0};  // of the encoder's steps this round
};
const char* MapPhaseName(int phase);  // "idle", "training the encoder", "embedding", "t-SNE"

// Scales the centred rows of `block` (dims x N) to total variance 1 (no-op if it is constant).
Eigen::MatrixXd StandardiseBlock(const Eigen::MatrixXd& block);

class MapBuilder {
 public:
  MapBuilder(int image_size, const MapConfig& config, uint64_t seed, ThreadPool* pool = nullptr);
  // Where Build says how far it is (null: nowhere); must outlive the builder.
  void set_progress(MapProgress* progress) { progress_ = progress; }

  // The map of round `round`; reward_embedding: dims x N, or null before the first reward
  // model.
  StatusOr<MapResult> Build(uint32_t round, const std::vector<Image>& frames,
                            const Eigen::MatrixXd* reward_embedding);

  // The encoder (if there is one yet), as one part of a checkpoint; a bad part changes nothing.
  void SaveTo(BinaryWriter* out) const;
  Status LoadFrom(BinaryReader* in);

 private:
  int image_size_;
  MapConfig config_;
  uint64_t seed_;
  ThreadPool* pool_;
  MapProgress* progress_ = nullptr;
  std::unique_ptr<ContrastiveEncoder> encoder_;
};

}  // namespace clrvis
