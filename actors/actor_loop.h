// ActorLoop: a rollout actor's logic without DDS — a RolloutWorker and a StateSampler driven by
// plain values. actors/actor_node.h wires it to DDS. One thread at a time.
//
// - Weights (OnWeights): a version not newer than the one it runs is refused and counted
//   (stale), as is a policy that does not fit the environment or a rollout order past its
//   bounds (malformed). The weights' rollout order (which slots this actor steps from which
//   state) goes to the worker.
// - Requests (OnRequest): to the sampler; one that is not this actor's, or invalid, is counted
//   (ignored).
// - The learner's status (OnLearnerStatus): STOPPING ends the actor's run (learner_finished);
//   one that names this actor suspect (it held work past its progress deadline:
//   learner/work_ledger.h) makes it say DEGRADED, counted (`suspected`).
// - Work(outputs): one slice of work — some rollout steps, their chunks to the outputs,
//   once a learner is there to send to; else one sampling episode, once the actor has the
//   request's policy version and the request's frame readers are matched (frames are volatile:
//   a reader that is not matched yet would miss them). While a request's states wait, every
//   10 s (by the injected clock) it says on stderr for what.
// - Faults, for tests only (`clrvis actor --fault NAME` under CLRVIS_TEST_FAULTS=1; no config
//   can ask for one): never-deliver takes its slots and sends nothing of them, its status still
//   coming (a live actor that is stuck); die-mid-sample kills its own process (SIGKILL) once it
//   has written its first sampling episode's frames, so it is lost holding sample slots whose
//   states it sent a part of at most (a crash mid-round, at a point a test can count on).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "actors/rollout_worker.h"
#include "actors/state_sampler.h"
#include "core/clock.h"
#include "core/config.h"
#include "core/nn/policy_snapshot.h"
#include "core/node_report.h"
#include "core/rollout_chunk.h"
#include "core/rollout_slot.h"
#include "core/sampling.h"

namespace clrvis {

struct ActorLoopOptions {
  RolloutWorkerOptions rollout;  // env, model file, actor id, chunk size
  int envs = 1;                  // slots it steps at once (told to the learner)
  RenderConfig render;
  enum class Fault { kNone, kNeverDeliver, kDieMidSample };
  Fault fault = Fault::kNone;  // for tests (see above)
};

struct ActorCounters {
  uint64_t stale_weights = 0, malformed_weights = 0, ignored_requests = 0;
};

// Which of the run's frame-reading roles the actor's frames reach, as its DDS endpoints say.
struct FrameReach {
  // the run's frame-reading roles (learner, embedder, labeler: core/dds/roles.h), and how many
  // of them have a reader of its frames matched; a request asking for more frame readers than
  // the run's roles asks for a recorder of the run as well (its `recorder` 0 or 1)
  int run_frame_roles = 3;
  int frame_roles = 0;
  int recorder = 0;
  int frame_readers = 0;  // matched readers in all
};

// Where the actor's work goes, and whom it reaches: asked only when the loop needs to know (a
// rollout slice asks for the learner alone; the roles' names only for the waiting message).
class ActorOutputs {
 public:
  virtual ~ActorOutputs() = default;
  virtual Status SendChunk(const RolloutChunk& chunk) = 0;
  virtual Status SendFrame(const LabelFrame& frame) = 0;
  virtual bool LearnerReads() const = 0;  // a reader of its chunks
  virtual FrameReach Frames() const = 0;
  virtual std::string FrameReaderRoles() const = 0;  // "learner, embedder"
};

class ActorLoop {
 public:
  static StatusOr<std::unique_ptr<ActorLoop>> Create(const ActorLoopOptions& options,
                                                     const Clock* clock);

  void OnWeights(uint64_t version, StatusOr<PolicySnapshot> policy, const RolloutOrder& rollout);
  void OnRequest(const SampleRequest& request);
  void OnLearnerStatus(const NodeReport& learner);
  // One slice of work; false if there was none.
  StatusOr<bool> Work(ActorOutputs* outputs);

  // role, id, round, health (DEGRADED while suspect), detail and the counters: suspected, envs,
  // steps, chunks, frames, stale_weights, malformed_weights, ignored_requests, policy_version,
  // learner_finished
  NodeReport Report() const;
  const ActorCounters& counters() const { return counters_; }
  uint64_t policy_version() const { return version_; }
  bool learner_finished() const { return learner_finished_; }

 private:
  ActorLoop(const ActorLoopOptions& options, const Clock* clock)
      : options_(options), clock_(clock) {}
  void SayWhyWaiting(const SampleRequest& request, const FrameReach& reach, int matched,
                     const ActorOutputs& outputs);

  ActorLoopOptions options_;
  const Clock* clock_;
  std::unique_ptr<RolloutWorker> worker_;
  std::unique_ptr<StateSampler> sampler_;
  std::unique_ptr<SnapshotPolicy> policy_;
  uint64_t version_ = 0;
  bool learner_finished_ = false;
  bool suspect_ = false;    // the learner's last status named this actor suspect
  uint64_t suspected_ = 0;  // learner statuses that did
  ActorCounters counters_;
  std::optional<double> waiting_since_s_, last_said_s_;
};

}  // namespace clrvis
