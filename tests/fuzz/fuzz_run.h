// The small run the DDS message and checkpoint fuzzers drive (tests/fuzz/*_fuzz.cc), and that
// their seed programs write samples and checkpoints of: Reacher, four states a round, tiny
// networks, so an input reaches a fit and a PPO update in a few milliseconds. (The DDS fuzzer
// needs only the learner's part; the embedder's is for the checkpoint fuzzer.)
#pragma once

#include <ftw.h>
#include <sys/stat.h>

#include <cstdio>
#include <string>

#include "embedder/map_builder.h"
#include "learner/clrvis_loop.h"

namespace clrvis::fuzz {

inline LoopOptions RunOptions(const std::string& run_dir) {
  LoopOptions o;
  o.env = "reacher";
  o.seed = 1;
  o.ppo.n_steps = 16;
  o.ppo.batch_size = 16;
  o.ppo.n_epochs = 1;
  o.ppo.hidden = {4};
  o.reward_model.hidden = {4};
  o.reward_model.batch_size = 4;
  o.reward_model.initial_steps = 2;
  o.reward_model.steps_per_round = 1;
  o.learner.feedback_interval = 16;
  o.learner.rounds = 2;
  o.learner.states_per_round = 4;
  o.run_dir = run_dir;
  return o;
}

// The embedder of the fuzzers' run: 16-pixel frames, a one-layer encoder.
inline constexpr int kImageSize = 16;
inline MapConfig EmbedderMapConfig() {
  MapConfig c;
  c.encoder.crop = 12;
  c.encoder.channels = {4};
  c.encoder.embedding_dim = 8;
  c.encoder.batch_size = 4;
  c.encoder.steps = 1;
  c.tsne.iterations = 20;
  c.tsne.exaggeration_iterations = 10;
  c.tsne.perplexity = 2;
  c.pca_dim = 4;
  return c;
}

// The topics of the DDS message fuzzer's samples (its inputs' first byte, modulo kTopics).
enum Topic : uint8_t {
  kChunk,
  kFrame,
  kRanking,
  kComparisons,
  kStatus,
  kPolicy,
  kRewardModel,
  kRequest,
  kTopics
};

// The checkpoints of the checkpoint fuzzer (its inputs' first byte, modulo kCheckpoints).
enum Checkpoint : uint8_t { kLearnerCheckpoint, kEmbedderCheckpoint, kCheckpoints };

// A loop's outputs that go nowhere.
class NoOutputs : public LoopOutputs {
 public:
  Status PublishPolicy(const PolicySnapshot&, const RolloutOrder&) override { return {}; }
  Status PublishRewardModel(const RewardNetWeights&) override { return {}; }
  Status RequestStates(const SampleRequest&) override { return {}; }
};

// Removes `dir` and everything in it, then makes it again, empty.
inline void FreshFolder(const std::string& dir) {
  ::nftw(
      dir.c_str(),
      [](const char* path, const struct stat*, int, struct FTW*) { return ::remove(path); }, 16,
      FTW_DEPTH | FTW_PHYS);
  ::mkdir(dir.c_str(), 0755);
}

}  // namespace clrvis::fuzz
