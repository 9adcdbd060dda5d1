// StateSampler: the sampling half of an actor. On a round's SampleRequest it runs
// mixed-policy episodes on an environment of its own (the paper, section 4: the current
// policy until a step T drawn uniformly from the episode length, uniform random actions
// after), picks states_per_episode steps of each at random, renders them offscreen and hands
// them out as LabelFrames, until it has its share of the request's states (the request's
// actors split them by their position in its list: core/sampling.h SampleShare). State ids
// follow core/sampling.h's layout, so no state is sampled twice.
//
// Requests (Offer): a repeated or older one is dropped; a request of the current round with a
// higher first_state_id asks for more states (the learner lost an actor) and waits until the
// current one is done; a request of a newer round drops both. Each request's episodes come from
// a random stream of its seed and this actor's position in it. One thread at a time.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "actors/env.h"
#include "actors/renderer.h"
#include "core/config.h"
#include "core/nn/policy_snapshot.h"
#include "core/sampling.h"
#include "core/status.h"

namespace clrvis {

class StateSampler {
 public:
  using FrameSink = std::function<Status(const LabelFrame&)>;
  enum class Offered { kQueued, kOld, kNotOurs, kInvalid };

  static StatusOr<std::unique_ptr<StateSampler>> Create(const std::string& env,
                                                        const std::string& model_file,
                                                        const RenderConfig& render,
                                                        std::string actor_id);

  Offered Offer(const SampleRequest& request);
  // The request being sampled, if any.
  const SampleRequest* current() const { return request_ ? &*request_ : nullptr; }
  // One mixed-policy episode of the current request with `policy`, its frames to `sink`.
  // Returns false if there is no request.
  StatusOr<bool> SampleEpisode(SnapshotPolicy* policy, const FrameSink& sink);

  int64_t last_round() const { return last_round_; }  // -1 before any request
  uint64_t frames() const { return frames_; }
  const Env& env() const { return *env_; }

 private:
  explicit StateSampler(std::string actor_id) : actor_id_(std::move(actor_id)) {}
  void StartNext();  // takes the next queued request: its share of the states and its seed

  std::string actor_id_;
  std::unique_ptr<Env> env_;
  std::unique_ptr<Renderer> renderer_;
  std::optional<SampleRequest> request_;  // being sampled
  std::deque<SampleRequest> queued_;      // of the same round, after request_
  int64_t last_round_ = -1;               // the newest request's round and first id
  uint64_t last_first_id_ = 0;
  int share_ = 0, sampled_ = 0, position_ = 0;
  std::mt19937_64 rng_;
  std::vector<double> action_;
  uint64_t frames_ = 0;
};

}  // namespace clrvis
