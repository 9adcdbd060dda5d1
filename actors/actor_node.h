// ActorNode: a rollout actor process: an ActorLoop (actors/actor_loop.h: weights, requests,
// the learner's word, the work) wired to DDS. All work happens on the thread that calls Run();
// Stop() may come from any thread.
//
// - Converts each sample to the loop's plain values; the loop's chunks and frames go out on
//   its writers, its report as NodeStatus about once a second (role "actor", with the
//   participant's foreign samples and the peer watch's discovery restarts; the learner counts
//   live actors by it).
// - Tells the loop, when it asks, who its writers reach: a learner for its chunks, and which of the
// run's
//   frame-reading roles (core/dds/roles.h NodeReadersOf) for its frames — roles, not a count a
//   recorder could fill.
// - Stops by itself (Run() returns, learner_finished() true) when the learner says the run is
//   over (its NodeStatus health STOPPING): actors on other hosts need no one to stop them.
// - Meets the learner, embedder and labeler within dds.discovery_deadline_s, or Run() returns
//   the discovery stall (core/dds/peer_watch.h) for its runner to make it again.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>

#include "actors/actor_loop.h"
#include "core/clock.h"
#include "core/dds/endpoint.h"
#include "core/dds/peer_watch.h"
#include "core/dds/take_loop.h"
#include "core/node_report.h"

namespace clrvis {

struct ActorNodeOptions : ActorLoopOptions {
  dds::ParticipantOptions dds;
};

class ActorNode : private ActorOutputs {
 public:
  static StatusOr<std::unique_ptr<ActorNode>> Create(const ActorNodeOptions& options);
  ~ActorNode() override;
  Status Run(const std::atomic<bool>* stop_flag);
  void Stop() { take_.Stop(); }
  NodeReport Report() const;
  const ActorCounters& counters() const { return loop_->counters(); }
  uint64_t policy_version() const { return loop_->policy_version(); }
  bool learner_finished() const { return loop_->learner_finished(); }
  const dds::PeerWatch& peers() const { return *peers_; }

 private:
  ActorNode() = default;
  Status SendChunk(const RolloutChunk& chunk) override;
  Status SendFrame(const LabelFrame& frame) override;
  bool LearnerReads() const override { return chunks_->Matched() > 0; }
  FrameReach Frames() const override;
  std::string FrameReaderRoles() const override;
  void PublishStatus();

  SteadyClock clock_;
  std::unique_ptr<ActorLoop> loop_;
  std::chrono::steady_clock::time_point last_status_{};
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::PeerWatch> peers_;  // the learner, embedder and labeler met in time
  std::unique_ptr<dds::Reader<msg::PolicyWeights>> weights_;
  std::unique_ptr<dds::Reader<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Writer<msg::RolloutChunk>> chunks_;
  std::unique_ptr<dds::Writer<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Writer<msg::NodeStatus>> status_;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> statuses_;
  dds::TakeLoop take_;
};

}  // namespace clrvis
