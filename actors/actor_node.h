// ActorNode: a rollout actor process. Steps `envs` environments with the newest PolicyWeights
// it has and publishes what it saw; on a SampleRequest it renders states for the labeler.
//
// - Weights: a version not newer than the one it runs is refused and counted (stale), as is a
//   message that does not fit the environment (malformed). The weights say how many steps
//   per environment to send with them (rollout_steps): the actor steps that many, publishes
//   them as RolloutChunks (one environment's consecutive steps each, at most max_chunk_steps
//   rows) and holds still until newer weights arrive. Episodes go on across chunks and
//   versions; each chunk says where in its episode it starts.
// - Sampling: a SampleRequest naming this actor (or naming none) makes it run mixed-policy
//   episodes on a separate environment — the current policy until a step T drawn uniformly
//   from the episode length, uniform random actions after — pick `states_per_episode` steps
//   of each at random, render them and publish LabelFrames, until it has its share of
//   states_wanted (the request's actors split it by their position in the list: no state is
//   sampled twice). State ids: first_state_id + (actor position << 24) + k. Frames (volatile)
//   go out only once the request's frame_readers are matched; chunks once a learner is.
//   A request of the same round with a higher first_state_id asks for more states (the
//   learner lost an actor mid-round): it waits until the current one is done. A request of a
//   newer round drops both.
// - Publishes NodeStatus about once a second (role "actor"; counters: envs, steps, chunks,
//   frames, stale and malformed samples, policy version); the learner counts live actors by it.
// - Stops by itself (Run() returns, learner_finished() true) when the learner says the run is
//   over (its NodeStatus health STOPPING): actors on other hosts need no one to stop them.
// All work happens on the thread that calls Run(); Stop() may come from any thread.
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "actors/env.h"
#include "actors/renderer.h"
#include "core/config.h"
#include "core/dds/endpoint.h"
#include "core/dds/take_loop.h"
#include "learner/policy_snapshot.h"

namespace clrvis {

struct ActorNodeOptions {
  std::string env = "reacher";
  std::string model_file;  // empty: built-in
  std::string actor_id = "actor-0";
  int envs = 1;
  RenderConfig render;
  uint64_t seed = 0;
  int max_chunk_steps = 1024;
  dds::ParticipantOptions dds;
};

struct ActorCounters {
  uint64_t steps = 0, chunks = 0, frames = 0;
  uint64_t stale_weights = 0, malformed_weights = 0, ignored_requests = 0;
};

class ActorNode {
 public:
  static StatusOr<std::unique_ptr<ActorNode>> Create(const ActorNodeOptions& options);
  ~ActorNode();
  Status Run(const std::atomic<bool>* stop_flag);
  void Stop() { loop_.Stop(); }
  const ActorCounters& counters() const { return counters_; }
  uint64_t policy_version() const { return version_; }
  bool learner_finished() const { return learner_finished_; }

 private:
  explicit ActorNode(const ActorNodeOptions& options);
  void OnWeights(const msg::PolicyWeights& weights);
  void OnRequest(const msg::SampleRequest& request);
  void OnStatus(const msg::NodeStatus& status);
  // a slice of work: up to `budget` env steps of rollout; returns false if there was none
  StatusOr<bool> StepRollout(int budget);
  Status PublishChunk(int e);
  // one mixed-policy episode of the pending request; returns false if there was none
  StatusOr<bool> SampleEpisode();
  // takes the next queued request (its share of the states and its seed)
  void StartRequest();
  void PublishStatus();

  ActorNodeOptions options_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<msg::PolicyWeights>> weights_;
  std::unique_ptr<dds::Reader<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Writer<msg::RolloutChunk>> chunks_;
  std::unique_ptr<dds::Writer<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Writer<msg::NodeStatus>> status_;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> statuses_;
  bool learner_finished_ = false;
  dds::TakeLoop loop_;

  std::unique_ptr<SnapshotPolicy> policy_;
  uint64_t version_ = 0;
  std::mt19937_64 rng_;

  // rollout: per env, the chunk being filled
  struct Stream {
    std::unique_ptr<Env> env;
    int remaining = 0;  // steps still to send with the current weights
    uint32_t first_episode_step = 0;
    msg::RolloutChunk chunk;
  };
  std::vector<Stream> streams_;
  uint64_t sequence_ = 0;
  std::vector<double> action_;

  // sampling
  std::unique_ptr<Env> sample_env_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<msg::SampleRequest> request_;  // being sampled
  std::deque<msg::SampleRequest> queued_;        // of the same round, after request_
  int64_t last_request_ = -1;                    // the newest request's round and first id
  uint64_t last_first_id_ = 0;
  int share_ = 0, sampled_ = 0, position_ = 0;
  std::mt19937_64 sample_rng_;

  ActorCounters counters_;
  std::chrono::steady_clock::time_point last_status_{};
};

}  // namespace clrvis
