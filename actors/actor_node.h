// ActorNode: a rollout actor process: a RolloutWorker and a StateSampler (actors/) wired to
// DDS. All work happens on the thread that calls Run(); Stop() may come from any thread.
//
// - Weights: a version not newer than the one it runs is refused and counted (stale), as is a
//   message that does not fit the environment (malformed). The weights' rollout order (which
//   slots this actor steps from which state) goes to the worker, whose chunks go out once a
//   learner is matched.
// - Sampling: a SampleRequest goes to the sampler, which samples once the actor has the
//   request's policy version and the request's frame_readers are matched (frames are
//   volatile: a reader that is not matched yet would miss them).
// - Publishes NodeStatus about once a second (role "actor"; counters: envs (how many slots it
//   would step at once), steps, chunks, frames, stale and malformed weights, ignored requests,
//   policy version); the learner counts live actors by it.
// - Stops by itself (Run() returns, learner_finished() true) when the learner says the run is
//   over (its NodeStatus health STOPPING): actors on other hosts need no one to stop them.
// - Says it is DEGRADED while the learner's NodeStatus names it suspect (it held work past its
//   progress deadline: learner/work_ledger.h), and counts the statuses that did (`suspected`).
// - Meets the learner, embedder and labeler within dds.discovery_deadline_s, or Run() returns
//   the discovery stall (core/dds/peer_watch.h) for its runner to make it again.
// - Faults, for tests only (`clrvis actor --fault NAME` under CLRVIS_TEST_FAULTS=1; no config
//   can ask for one): never-deliver takes its slots and sends nothing of them, its status still
//   coming every second (a live actor that is stuck); die-mid-sample kills its own process
//   (SIGKILL) once it has written its first sampling episode's frames, so it is lost holding
//   sample slots whose states it sent a part of at most (a crash mid-round, at a point a test
//   can count on).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "actors/rollout_worker.h"
#include "actors/state_sampler.h"
#include "core/clock.h"
#include "core/config.h"
#include "core/dds/endpoint.h"
#include "core/dds/peer_watch.h"
#include "core/dds/take_loop.h"
#include "core/node_report.h"

namespace clrvis {

struct ActorNodeOptions {
  RolloutWorkerOptions rollout;  // env, model file, actor id, chunk size
  int envs = 1;                  // slots it steps at once (told to the learner)
  RenderConfig render;
  dds::ParticipantOptions dds;
  enum class Fault { kNone, kNeverDeliver, kDieMidSample };
  Fault fault = Fault::kNone;  // for tests (see above)
};

struct ActorCounters {
  uint64_t stale_weights = 0, malformed_weights = 0, ignored_requests = 0;
};

class ActorNode {
 public:
  static StatusOr<std::unique_ptr<ActorNode>> Create(const ActorNodeOptions& options);
  ~ActorNode();
  Status Run(const std::atomic<bool>* stop_flag);
  void Stop() { loop_.Stop(); }
  NodeReport Report() const;
  const ActorCounters& counters() const { return counters_; }
  uint64_t policy_version() const { return version_; }
  bool learner_finished() const { return learner_finished_; }
  const dds::PeerWatch& peers() const { return *peers_; }

 private:
  explicit ActorNode(const ActorNodeOptions& options) : options_(options) {}
  void OnWeights(const msg::PolicyWeights& weights);
  void OnRequest(const msg::SampleRequest& request);
  void OnStatus(const msg::NodeStatus& status);
  // a slice of work: some rollout steps, or else one sampling episode; false if there was none
  StatusOr<bool> Work();
  // every 10 s while a request's states wait for their policy or frame readers, says which
  void SayWhyWaiting(const SampleRequest& request, int matched);
  void PublishStatus();

  ActorNodeOptions options_;
  std::unique_ptr<RolloutWorker> worker_;
  std::unique_ptr<StateSampler> sampler_;
  std::unique_ptr<SnapshotPolicy> policy_;
  uint64_t version_ = 0;
  bool learner_finished_ = false;
  bool suspect_ = false;    // the learner's last status named this actor suspect
  uint64_t suspected_ = 0;  // learner statuses that did
  ActorCounters counters_;
  std::optional<std::chrono::steady_clock::time_point> waiting_since_, last_said_;
  std::chrono::steady_clock::time_point last_status_{};

  SteadyClock clock_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::PeerWatch> peers_;  // the learner, embedder and labeler met in time
  std::unique_ptr<dds::Reader<msg::PolicyWeights>> weights_;
  std::unique_ptr<dds::Reader<msg::SampleRequest>> requests_;
  std::unique_ptr<dds::Writer<msg::RolloutChunk>> chunks_;
  std::unique_ptr<dds::Writer<msg::LabelFrame>> frames_;
  std::unique_ptr<dds::Writer<msg::NodeStatus>> status_;
  std::unique_ptr<dds::Reader<msg::NodeStatus>> statuses_;
  dds::TakeLoop loop_;
};

}  // namespace clrvis
