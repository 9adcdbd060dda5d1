// LearnerNode: the learner process: the CLRVis loop (learner/clrvis_loop.h, Algorithm 1) wired
// to DDS. It takes RolloutChunk, LabelFrame, ClusterRanking, Comparisons and the actors'
// NodeStatus, hands each to the loop as a plain value, ticks the loop every 20 ms, and
// publishes what the loop asks for (PolicyWeights, RewardModelWeights, SampleRequest) and the
// learner's NodeStatus about once a second (STOPPING when the run is over, a few times: actors
// on other hosts stop when they hear it; DEGRADED with the error when it stops on one, a few
// times too: the launcher repeats it, as the learner's own log may be on a full disk). All work
// happens on the thread that calls Run(); Stop() may be called from any thread.
//
// Discovery that recovers (core/dds/peer_watch.h): a role it works with that has not matched
// within dds.discovery_deadline_s (a DDS Security handshake that never finished, as seen
// between two nodes started together) has the learner make a new participant with new
// endpoints, keeping the loop and everything it holds, and publish again what the others need
// of it (the reward model, the policy, the round's request: the loop's Republish); a few
// times, with a back-off, then it waits on, saying so.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>

#include "core/clock.h"
#include "core/dds/endpoint.h"
#include "core/dds/peer_watch.h"
#include "core/dds/take_loop.h"
#include "learner/clrvis_loop.h"

namespace clrvis {

struct LearnerNodeOptions {
  LoopOptions loop;
  dds::ParticipantOptions dds;
};

class LearnerNode : private LoopOutputs {
 public:
  static StatusOr<std::unique_ptr<LearnerNode>> Create(const LearnerNodeOptions& options);
  ~LearnerNode() override;
  // Until the run is done (returns OK with finished() true), Stop(), or an error.
  Status Run(const std::atomic<bool>* stop_flag);
  void Stop();
  bool finished() const { return loop_->done(); }
  // the loop's report; DEGRADED with the error the node stopped on, if it did
  NodeReport Report() const;
  const ClrvisLoop& loop() const { return *loop_; }

 private:
  explicit LearnerNode(const LearnerNodeOptions& options) : options_(options) {}
  // The participant, its endpoints and the take loop over them, made (again): the
  // participant's `restarts`-th since the first.
  Status Connect(int restarts);
  Status PublishPolicy(const PolicySnapshot& policy, const RolloutOrder& rollout) override;
  Status PublishRewardModel(const RewardNetWeights& weights) override;
  Status RequestStates(const SampleRequest& request) override;
  void PublishStatus();

  LearnerNodeOptions options_;
  SteadyClock clock_;
  std::unique_ptr<ClrvisLoop> loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::PeerWatch> peers_;  // the roles met by this participant
  std::unique_ptr<dds::Writer<msg::PolicyWeights>> weights_;
  std::unique_ptr<dds::Writer<msg::RewardModelWeights>> reward_weights_;
  std::unique_ptr<dds::Writer<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Writer<msg::NodeStatus>> status_;
  std::unique_ptr<dds::Reader<msg::RolloutChunk>> chunks_;
  std::unique_ptr<dds::Reader<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Reader<msg::ClusterRanking>> rankings_;
  std::unique_ptr<dds::Reader<msg::Comparisons>> comparisons_;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> statuses_;
  std::mutex take_loop_mutex_;  // Stop() from another thread while a new one is made
  std::unique_ptr<dds::TakeLoop> take_loop_;
  std::atomic<bool> stopping_{false};
  double last_status_s_ = -1e300;
  Status failure_;  // what Run() stopped on
};

}  // namespace clrvis
