// RolloutWorker: the rollout half of an actor. The learner's PolicyWeights say which rollout
// slots (core/rollout_slot.h) this actor steps, how far, and from which state; the worker
// restores each slot's environment from that state, steps it with the policy (the slot's own
// action stream, resets with the slot's episode seeds) and cuts what it does into RolloutChunks
// of at most max_chunk_steps rows, each ending with the state the slot reached. It holds still
// when its work is done, until newer weights give it more.
//
// A slot's rows are a function of its start state, the policy and the run seed alone, so the
// same slot stepped by any actor, after any restart, gives the same bytes. The per-step path
// allocates nothing: chunks are filled in place (reserved once) and handed to the sink by
// reference. One thread at a time.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "actors/env.h"
#include "core/nn/policy_snapshot.h"
#include "core/random.h"
#include "core/rollout_chunk.h"
#include "core/rollout_slot.h"
#include "core/status.h"

namespace clrvis {

struct RolloutWorkerOptions {
  std::string env = "reacher";
  std::string model_file;  // empty: built-in
  std::string actor_id = "actor-0";
  int max_chunk_steps = 1024;
};

class RolloutWorker {
 public:
  // Receives each chunk when it is complete; the chunk is reused after it returns.
  using ChunkSink = std::function<Status(const RolloutChunk&)>;

  static StatusOr<std::unique_ptr<RolloutWorker>> Create(const RolloutWorkerOptions& options);

  // The work of policy `version` for the run with seed `seed`: this actor's entries of `work`
  // (others' are ignored). Work of an older version not yet sent is dropped. A start state
  // that does not fit the environment is an error, and then there is no work.
  Status SetWork(uint64_t version, uint64_t seed, const std::vector<SlotWork>& work);
  // Up to `budget` env steps with `policy` (of the version last set), chunks to `sink`.
  // Returns the steps taken: 0 when there is nothing to do.
  StatusOr<int> Step(SnapshotPolicy* policy, int budget, const ChunkSink& sink);

  bool has_work() const;
  int slots() const { return static_cast<int>(work_.size()); }
  uint64_t steps() const { return steps_; }
  uint64_t chunks() const { return sequence_; }

 private:
  explicit RolloutWorker(const RolloutWorkerOptions& options) : options_(options) {}
  StatusOr<Env*> EnvOf(uint32_t slot);
  Status Send(const ChunkSink& sink);

  // one slot being stepped
  struct Job {
    uint32_t slot = 0;
    int remaining = 0;
    SlotState state;  // kept up to date as it steps (physics read when a chunk ends)
    StreamRng rng;
  };
  RolloutWorkerOptions options_;
  std::map<uint32_t, std::unique_ptr<Env>> envs_;  // by slot, made when first given
  std::vector<Job> work_;
  size_t current_ = 0;  // the job being stepped
  RolloutChunk chunk_;
  uint64_t version_ = 0, seed_ = 0, sequence_ = 0, steps_ = 0;
  std::vector<double> action_, obs_;
};

}  // namespace clrvis
