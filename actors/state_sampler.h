// StateSampler: the sampling half of an actor. A round's SampleRequest names the sample slots
// this actor samples (core/sampling.h); for each, it runs mixed-policy episodes on an
// environment of its own (the paper, section 4: the current policy until a step T drawn
// uniformly from the episode length, uniform random actions after), picks states_per_episode
// steps of each at random, renders them offscreen and hands them out as LabelFrames, until the
// slot has its share of the round's states. Everything a slot does comes from its own random
// stream (SeedOf(request seed, "sample", {slot})), so the same slot gives the same states with
// the same ids whichever actor samples it.
//
// Requests (Offer): a repeated or older one is dropped; a later request of the current round
// (a lost actor's slots handed on, or the round asked again by a resumed learner) adds its
// slots that are not queued already after the current ones (a slot sampled before is sampled
// again: its frames are the same, and receivers keep one of each); a request of a newer round
// drops what is left of the last one. One thread at a time.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "actors/env.h"
#include "actors/renderer.h"
#include "core/config.h"
#include "core/nn/policy_snapshot.h"
#include "core/random.h"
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
  // The request whose slot is being sampled, if any.
  const SampleRequest* current() const { return jobs_.empty() ? nullptr : &jobs_.front().request; }
  // One mixed-policy episode of the current slot with `policy`, its frames to `sink`.
  // Returns false if there is nothing to sample.
  StatusOr<bool> SampleEpisode(SnapshotPolicy* policy, const FrameSink& sink);

  int64_t last_round() const { return last_round_; }  // -1 before any request
  uint64_t frames() const { return frames_; }
  const Env& env() const { return *env_; }

 private:
  explicit StateSampler(std::string actor_id) : actor_id_(std::move(actor_id)) {}
  bool Queued(uint32_t slot) const;

  // one sample slot of a request
  struct Job {
    SampleRequest request;
    uint32_t slot = 0;
    uint32_t share = 0, sampled = 0;
    StreamRng rng;
  };
  std::string actor_id_;
  std::unique_ptr<Env> env_;
  std::unique_ptr<Renderer> renderer_;
  std::deque<Job> jobs_;     // the current round's slots, the one being sampled first
  int64_t last_round_ = -1;  // the newest request's round and number
  uint64_t last_request_ = 0;
  std::vector<double> action_;
  uint64_t frames_ = 0;
};

}  // namespace clrvis
