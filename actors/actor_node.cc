#include "actors/actor_node.h"

#include "core/dds/node_status_msg.h"
#include "core/dds/role_endpoints.h"
#include "core/dds/rollout_msg.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"

namespace clrvis {

ActorNode::~ActorNode() = default;

StatusOr<std::unique_ptr<ActorNode>> ActorNode::Create(const ActorNodeOptions& o) {
  std::unique_ptr<ActorNode> node(new ActorNode());
  CLRVIS_ASSIGN_OR_RETURN(node->loop_, ActorLoop::Create(o, &node->clock_));
  CLRVIS_ASSIGN_OR_RETURN(node->participant_, dds::Participant::Create(o.dds));
  auto* p = node->participant_.get();
  CLRVIS_ASSIGN_OR_RETURN(auto endpoints, dds::RoleEndpoints::Of(p, "actor"));
  node->peers_ = dds::WatchPeersOf(p, endpoints.role(), o.dds.discovery_deadline_s, &node->clock_);
  CLRVIS_ASSIGN_OR_RETURN(node->weights_, endpoints.MakeReader<msg::PolicyWeights>());
  CLRVIS_ASSIGN_OR_RETURN(node->requests_, endpoints.MakeReader<msg::SampleRequest>());
  CLRVIS_ASSIGN_OR_RETURN(node->chunks_, endpoints.MakeWriter<msg::RolloutChunk>());
  CLRVIS_ASSIGN_OR_RETURN(node->frames_, endpoints.MakeWriter<msg::LabelFrame>());
  CLRVIS_ASSIGN_OR_RETURN(node->status_, endpoints.MakeWriter<msg::NodeStatus>());
  CLRVIS_ASSIGN_OR_RETURN(node->statuses_, endpoints.MakeReader<msg::NodeStatus>());
  CLRVIS_RETURN_IF_ERROR(endpoints.AllMade());
  ActorLoop* loop = node->loop_.get();
  dds::TakeLoop* take = &node->take_;
  CLRVIS_RETURN_IF_ERROR(node->take_.Add<msg::PolicyWeights>(
      node->weights_.get(), [loop](const msg::PolicyWeights& w) {
        loop->OnWeights(w.version(), FromMessage(w), RolloutOf(w));
      }));
  CLRVIS_RETURN_IF_ERROR(node->take_.Add<msg::SampleRequest>(
      node->requests_.get(),
      [loop](const msg::SampleRequest& r) { loop->OnRequest(FromMessage(r)); }));
  CLRVIS_RETURN_IF_ERROR(node->take_.Add<msg::NodeStatus>(node->statuses_.get(),
                                                          [loop, take](const msg::NodeStatus& s) {
                                                            if (s.role() != "learner") return;
                                                            loop->OnLearnerStatus(FromMessage(s));
                                                            if (loop->learner_finished())
                                                              take->Stop();
                                                          }));
  return node;
}

Status ActorNode::SendChunk(const RolloutChunk& chunk) { return chunks_->Write(ToMessage(chunk)); }
Status ActorNode::SendFrame(const LabelFrame& frame) { return frames_->Write(ToMessage(frame)); }

FrameReach ActorNode::Frames() const {
  static const std::vector<std::string> kReaders =
      dds::NodeReadersOf(dds::TopicTraits<msg::LabelFrame>::kName);
  FrameReach r;
  r.run_frame_roles = static_cast<int>(kReaders.size());
  r.frame_roles = frames_->RolesMatched(kReaders);
  r.recorder = frames_->RolesMatched({"recorder"});
  r.frame_readers = frames_->Matched();
  return r;
}

std::string ActorNode::FrameReaderRoles() const {
  std::string roles;
  for (const std::string& role : frames_->ReaderRoles()) {
    roles += (roles.empty() ? "" : ", ") + (role.empty() ? "?" : role);
  }
  return roles;
}

NodeReport ActorNode::Report() const {
  NodeReport r = loop_->Report();
  dds::AddPeerWaiting(*peers_, &r);
  r.Add("foreign_samples", participant_->foreign_samples());
  return r;
}

void ActorNode::PublishStatus() {
  (void)status_->Write(ToMessage(Report()));  // best effort: the next one follows in a second
  last_status_ = std::chrono::steady_clock::now();
}

Status ActorNode::Run(const std::atomic<bool>* stop_flag) {
  while (!take_.stopped() && !(stop_flag != nullptr && stop_flag->load())) {
    CLRVIS_RETURN_IF_ERROR(peers_->Check());
    if (std::chrono::steady_clock::now() - last_status_ >= std::chrono::seconds(1)) {
      PublishStatus();
    }
    CLRVIS_ASSIGN_OR_RETURN(bool worked, loop_->Work(this));
    if (worked) {
      take_.Poll();
    } else {
      CLRVIS_RETURN_IF_ERROR(take_.WaitAndPoll(std::chrono::milliseconds(200)).status());
    }
  }
  return Status::Ok();
}

}  // namespace clrvis
