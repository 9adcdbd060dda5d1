#include "learner/learner_node.h"

#include <thread>

#include "core/dds/feedback_msg.h"
#include "core/dds/node_status_msg.h"
#include "core/dds/roles.h"
#include "core/dds/rollout_msg.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"

namespace clrvis {

LearnerNode::~LearnerNode() = default;

StatusOr<std::unique_ptr<LearnerNode>> LearnerNode::Create(const LearnerNodeOptions& o) {
  std::unique_ptr<LearnerNode> node(new LearnerNode());
  CLRVIS_ASSIGN_OR_RETURN(node->loop_, ClrvisLoop::Create(o.loop, &node->clock_, node.get()));
  CLRVIS_ASSIGN_OR_RETURN(node->participant_, dds::Participant::Create(o.dds));
  auto* p = node->participant_.get();
  node->peers_ = std::make_unique<dds::PeerWatch>(dds::PeersOf("learner"), /*deadline_s=*/0,
                                                  &node->clock_, [p] { return p->MatchedRoles(); });
  CLRVIS_ASSIGN_OR_RETURN(node->weights_, dds::Writer<msg::PolicyWeights>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->reward_weights_, dds::Writer<msg::RewardModelWeights>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->requests_, dds::Writer<msg::SampleRequest>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->status_, dds::Writer<msg::NodeStatus>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->chunks_, dds::Reader<msg::RolloutChunk>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->frames_, dds::Reader<msg::LabelFrame>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->rankings_, dds::Reader<msg::ClusterRanking>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->comparisons_, dds::Reader<msg::Comparisons>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->statuses_, dds::Reader<msg::NodeStatus>::Create(p));
  ClrvisLoop* loop = node->loop_.get();
  dds::TakeLoop& take = node->take_loop_;
  CLRVIS_RETURN_IF_ERROR(take.Add<msg::RolloutChunk>(
      node->chunks_.get(), [loop](const msg::RolloutChunk& c) { loop->OnChunk(FromMessage(c)); }));
  CLRVIS_RETURN_IF_ERROR(take.Add<msg::LabelFrame>(
      node->frames_.get(), [loop](const msg::LabelFrame& f) { loop->OnFrame(FromMessage(f)); }));
  CLRVIS_RETURN_IF_ERROR(take.Add<msg::ClusterRanking>(
      node->rankings_.get(),
      [loop](const msg::ClusterRanking& r) { loop->OnRanking(FromMessage(r)); }));
  CLRVIS_RETURN_IF_ERROR(take.Add<msg::Comparisons>(
      node->comparisons_.get(),
      [loop](const msg::Comparisons& c) { loop->OnComparisons(FromMessage(c)); }));
  CLRVIS_RETURN_IF_ERROR(
      take.Add<msg::NodeStatus>(node->statuses_.get(), [loop](const msg::NodeStatus& s) {
        const NodeReport report = FromMessage(s);
        if (report.role == "actor") loop->OnActorStatus(report.node_id);
      }));
  return node;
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
  CLRVIS_RETURN_IF_ERROR(take_loop_.Run(
      std::chrono::milliseconds(20),
      [this, &error] {
        (void)peers_->Check();  // never stalls (deadline 0): what it has met, for the status
        if (clock_.Seconds() - last_status_s_ >= 1.0) PublishStatus();
        error = loop_->Tick();
        if (!error.ok() || loop_->done()) take_loop_.Stop();
      },
      stop_flag));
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
