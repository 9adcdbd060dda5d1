// EmbedderNode: the embedder process: an EmbedderLoop (embedder/embedder_loop.h: a round's
// requests, frames and reward model in, its map out) wired to DDS. All work happens on the
// thread that calls Run(), in a WaitSet loop; Stop() may be called from any thread.
//
// - Frames come through the frame gate (core/frame_gate.h: an actor's frames of the slots the
//   learner dealt it, under the certificate the learner holds its id bound to; a request opens
//   its round before the frames it lets through); the loop's maps go out as StateMap.
// - Its NodeStatus (core/dds/status_beacon.h, also while a map is being built) is the loop's
//   report with the gate's and the participant's counters and the peer watch's wait; the
//   encoder's step and phase are read live from the builder.
// - Discovery that recovers (core/dds/peer_watch.h): a role not met within
//   dds.discovery_deadline_s stops the node with the stall while it has taken no frame and made
//   no map (a new participant would lose nothing), for its runner to make it again.
#pragma once

#include <atomic>
#include <memory>

#include "core/clock.h"
#include "core/dds/endpoint.h"
#include "core/dds/gated_frames.h"
#include "core/dds/peer_watch.h"
#include "core/dds/status_beacon.h"
#include "core/dds/take_loop.h"
#include "core/node_report.h"
#include "embedder/embedder_loop.h"

namespace clrvis {

struct EmbedderNodeOptions : EmbedderLoopOptions {
  dds::ParticipantOptions dds;
};

class EmbedderNode : private EmbedderOutputs {
 public:
  static StatusOr<std::unique_ptr<EmbedderNode>> Create(const EmbedderNodeOptions& options);
  Status Run(const std::atomic<bool>* stop_flag);
  void Stop() { take_.Stop(); }
  int maps_published() const { return loop_->maps_published(); }
  NodeReport Report() const;

 private:
  EmbedderNode() = default;
  void Tick();
  Status SendMap(const StateMap& map) override;
  void Building(const NodeReport& report) override;

  SteadyClock clock_;
  std::unique_ptr<EmbedderLoop> loop_;
  std::unique_ptr<dds::Participant> participant_;
  // the learner, labeler and actors met in time; it may stall the node only while the loop is
  // fresh (a new participant would miss the frames it had)
  std::unique_ptr<dds::PeerWatch> peers_;
  std::unique_ptr<dds::Reader<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Reader<msg::LabelFrame>> frames_;
  FrameGate<msg::LabelFrame> gate_;
  std::unique_ptr<dds::Reader<msg::RewardModelWeights>> reward_weights_;
  std::unique_ptr<dds::Writer<msg::StateMap>> maps_;
  dds::TakeLoop take_;
  Status stalled_;                             // the discovery stall Run() returns
  std::unique_ptr<dds::StatusBeacon> beacon_;  // last: stopped before what it reads goes
};

}  // namespace clrvis
