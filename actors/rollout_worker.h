// RolloutWorker: the rollout half of an actor. Steps the actor's environments with the policy
// it was last given and cuts what they do into RolloutChunks for the learner: one
// environment's consecutive steps each, at most max_chunk_steps rows, all of one policy
// version. The learner's PolicyWeights say how many steps per environment to send with them
// (SetRollout); the worker steps that many and then holds still until it is given more.
// Episodes go on across chunks and versions; each chunk says where in its episode it starts.
//
// Deterministic under its seed (environment e reset with seed * 1000 + e, actions from one
// stream). The per-step path allocates nothing: chunks are filled in place (reserved once)
// and handed to the sink by reference. One thread at a time.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "actors/env.h"
#include "core/nn/policy_snapshot.h"
#include "core/rollout_chunk.h"
#include "core/status.h"

namespace clrvis {

struct RolloutWorkerOptions {
  std::string env = "reacher";
  std::string model_file;  // empty: built-in
  std::string actor_id = "actor-0";
  int envs = 1;  // 1..256
  uint64_t seed = 0;
  int max_chunk_steps = 1024;
};

class RolloutWorker {
 public:
  // Receives each chunk when it is complete; the chunk is reused after it returns.
  using ChunkSink = std::function<Status(const RolloutChunk&)>;

  static StatusOr<std::unique_ptr<RolloutWorker>> Create(const RolloutWorkerOptions& options);

  // Every environment is to send `steps` steps of policy `version`; rows of an older version
  // not yet sent are dropped (never sent with newer weights).
  void SetRollout(uint64_t version, int steps);
  // Up to `budget` env steps with `policy` (of the version last set), chunks to `sink`.
  // Returns the steps taken: 0 when there is nothing to do.
  StatusOr<int> Step(SnapshotPolicy* policy, int budget, const ChunkSink& sink);

  bool has_work() const;
  int envs() const { return static_cast<int>(streams_.size()); }
  uint64_t steps() const { return steps_; }
  uint64_t chunks() const { return sequence_; }

 private:
  explicit RolloutWorker(const RolloutWorkerOptions& options)
      : options_(options), rng_(options.seed) {}
  Status Send(int env_index, const ChunkSink& sink);

  struct Stream {
    std::unique_ptr<Env> env;
    int remaining = 0;  // steps still to send with the current weights
    RolloutChunk chunk;
  };
  RolloutWorkerOptions options_;
  std::vector<Stream> streams_;
  std::mt19937_64 rng_;
  std::vector<double> action_, obs_;
  uint64_t version_ = 0, sequence_ = 0, steps_ = 0;
};

}  // namespace clrvis
