#include "learner/learner_node.h"

#include <thread>

#include "core/dds/feedback_msg.h"
#include "core/dds/node_status_msg.h"
#include "core/dds/role_endpoints.h"
#include "core/dds/rollout_msg.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"

namespace clrvis {

LearnerNode::~LearnerNode() = default;

namespace {

// participants the learner makes, in all, for one stalled discovery after another
constexpr int kParticipants = 4;

}  // namespace

StatusOr<std::unique_ptr<LearnerNode>> LearnerNode::Create(const LearnerNodeOptions& o) {
  std::unique_ptr<LearnerNode> node(new LearnerNode(o));
  CLRVIS_ASSIGN_OR_RETURN(node->loop_, ClrvisLoop::Create(o.loop, &node->clock_, node.get()));
  CLRVIS_RETURN_IF_ERROR(node->Connect(0));
  return node;
}

Status LearnerNode::Connect(int restarts) {
  {
    std::lock_guard<std::mutex> lock(take_loop_mutex_);
    take_loop_.reset();  // the readers' conditions go before the readers
  }
  // the old participant's entities, newest first, then the participant
  statuses_.reset();
  comparisons_.reset();
  rankings_.reset();
  frames_.reset();
  chunks_.reset();
  status_.reset();
  requests_.reset();
  reward_weights_.reset();
  weights_.reset();
  peers_.reset();
  participant_.reset();
  dds::ParticipantOptions po = options_.dds;
  po.discovery_restarts = restarts;
  CLRVIS_ASSIGN_OR_RETURN(participant_, dds::Participant::Create(po));
  auto* p = participant_.get();
  CLRVIS_ASSIGN_OR_RETURN(auto endpoints, dds::RoleEndpoints::Of(p, "learner"));
  peers_ = dds::WatchPeersOf(p, endpoints.role(),
                             restarts + 1 < kParticipants ? po.discovery_deadline_s : 0, &clock_);
  CLRVIS_ASSIGN_OR_RETURN(weights_, endpoints.MakeWriter<msg::PolicyWeights>());
  CLRVIS_ASSIGN_OR_RETURN(reward_weights_, endpoints.MakeWriter<msg::RewardModelWeights>());
  CLRVIS_ASSIGN_OR_RETURN(requests_, endpoints.MakeWriter<msg::SampleRequest>());
  CLRVIS_ASSIGN_OR_RETURN(status_, endpoints.MakeWriter<msg::NodeStatus>());
  CLRVIS_ASSIGN_OR_RETURN(chunks_, endpoints.MakeReader<msg::RolloutChunk>());
  CLRVIS_ASSIGN_OR_RETURN(frames_, endpoints.MakeReader<msg::LabelFrame>());
  CLRVIS_ASSIGN_OR_RETURN(rankings_, endpoints.MakeReader<msg::ClusterRanking>());
  CLRVIS_ASSIGN_OR_RETURN(comparisons_, endpoints.MakeReader<msg::Comparisons>());
  CLRVIS_ASSIGN_OR_RETURN(statuses_, endpoints.MakeReader<msg::NodeStatus>());
  CLRVIS_RETURN_IF_ERROR(endpoints.AllMade());
  auto take = std::make_unique<dds::TakeLoop>();
  ClrvisLoop* loop = loop_.get();
  // an actor's work and status with the certificate it came under (core/actor_identities.h)
  using Writer = dds::Participant::SampleWriter;
  CLRVIS_RETURN_IF_ERROR(take->AddWithWriter<msg::RolloutChunk>(
      chunks_.get(), [loop](const msg::RolloutChunk& c, const Writer& w) {
        loop->OnChunk(FromMessage(c), w.identity);
      }));
  CLRVIS_RETURN_IF_ERROR(take->AddWithWriter<msg::LabelFrame>(
      frames_.get(), [loop](const msg::LabelFrame& f, const Writer& w) {
        loop->OnFrame(FromMessage(f), w.identity);
      }));
  CLRVIS_RETURN_IF_ERROR(take->Add<msg::ClusterRanking>(
      rankings_.get(), [loop](const msg::ClusterRanking& r) { loop->OnRanking(FromMessage(r)); }));
  CLRVIS_RETURN_IF_ERROR(take->Add<msg::Comparisons>(
      comparisons_.get(),
      [loop](const msg::Comparisons& c) { loop->OnComparisons(FromMessage(c)); }));
  CLRVIS_RETURN_IF_ERROR(take->AddWithWriter<msg::NodeStatus>(
      statuses_.get(), [loop](const msg::NodeStatus& s, const Writer& w) {
        const NodeReport report = FromMessage(s);
        if (report.role == "actor") loop->OnActorStatus(report.node_id, w.identity);
        loop->OnNodeStatus(report);
      }));
  std::lock_guard<std::mutex> lock(take_loop_mutex_);
  take_loop_ = std::move(take);
  if (stopping_.load()) take_loop_->Stop();
  return Status::Ok();
}

void LearnerNode::Stop() {
  stopping_.store(true);
  std::lock_guard<std::mutex> lock(take_loop_mutex_);
  if (take_loop_) take_loop_->Stop();
}

Status LearnerNode::PublishPolicy(const PolicySnapshot& policy, const RolloutOrder& rollout) {
  return weights_->Write(ToMessage(policy, rollout));
}

Status LearnerNode::PublishRewardModel(const RewardNetWeights& weights) {
  return reward_weights_->Write(ToMessage(weights));
}

Status LearnerNode::RequestStates(const SampleRequest& request) {
  return requests_->Write(ToMessage(request));
}

NodeReport LearnerNode::Report() const {
  NodeReport r = loop_->Report();
  if (r.health != Health::kStopping) dds::AddPeerWaiting(*peers_, &r);
  r.Add("foreign_samples", participant_->foreign_samples());
  if (!failure_.ok()) {
    r.health = Health::kDegraded;
    r.detail = failure_.ToString();
  }
  return r;
}

void LearnerNode::PublishStatus() {
  (void)status_->Write(ToMessage(Report()));  // best effort
  last_status_s_ = clock_.Seconds();
}

Status LearnerNode::Run(const std::atomic<bool>* stop_flag) {
  CLRVIS_RETURN_IF_ERROR(loop_->Start());
  Status error;
  for (;;) {
    Status stalled;
    CLRVIS_RETURN_IF_ERROR(take_loop_->Run(
        std::chrono::milliseconds(20),
        [this, &error, &stalled] {
          stalled = peers_->Check();
          if (clock_.Seconds() - last_status_s_ >= 1.0) PublishStatus();
          error = loop_->Tick();
          if (!error.ok() || loop_->done() || !stalled.ok()) take_loop_->Stop();
        },
        stop_flag));
    const bool stop = stopping_.load() || (stop_flag != nullptr && stop_flag->load());
    if (stalled.ok() || !error.ok() || loop_->done() || stop) break;
    // a new participant, the loop as it is; then what the others need of it again
    const int restarts = peers_->restarts() + 1;
    const int wait_s = dds::BackOffSeconds(restarts);
    std::printf("learner: %s; a new participant in %d s (the run's state stays)\n",
                stalled.message().c_str(), wait_s);
    std::fflush(stdout);
    dds::SleepUnless(wait_s, stop_flag);
    CLRVIS_RETURN_IF_ERROR(Connect(restarts));
    CLRVIS_RETURN_IF_ERROR(loop_->Republish());
  }
  failure_ = error;
  PublishStatus();
  if (loop_->done() || !failure_.ok()) {
    // best effort, so say it a few times: actors on other hosts stop when they hear it, the
    // launcher says why the learner stopped
    for (int k = 0; k < 3; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      PublishStatus();
    }
  }
  if (!error.ok()) return error;
  return loop_->Stop();
}

}  // namespace clrvis
