#include "embedder/embedder_node.h"

#include "core/dds/map_msg.h"
#include "core/dds/role_endpoints.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"

namespace clrvis {

StatusOr<std::unique_ptr<EmbedderNode>> EmbedderNode::Create(const EmbedderNodeOptions& o) {
  std::unique_ptr<EmbedderNode> node(new EmbedderNode());
  CLRVIS_ASSIGN_OR_RETURN(node->loop_, EmbedderLoop::Create(o, &node->clock_));
  CLRVIS_ASSIGN_OR_RETURN(node->participant_, dds::Participant::Create(o.dds));
  auto* p = node->participant_.get();
  CLRVIS_ASSIGN_OR_RETURN(auto endpoints, dds::RoleEndpoints::Of(p, "embedder"));
  node->peers_ = dds::WatchPeersOf(p, endpoints.role(), o.dds.discovery_deadline_s, &node->clock_);
  CLRVIS_ASSIGN_OR_RETURN(node->requests_, endpoints.MakeReader<msg::SampleRequest>());
  CLRVIS_ASSIGN_OR_RETURN(node->frames_, endpoints.MakeReader<msg::LabelFrame>());
  CLRVIS_ASSIGN_OR_RETURN(node->reward_weights_, endpoints.MakeReader<msg::RewardModelWeights>());
  CLRVIS_ASSIGN_OR_RETURN(node->maps_, endpoints.MakeWriter<msg::StateMap>());
  CLRVIS_ASSIGN_OR_RETURN(auto status, endpoints.MakeWriter<msg::NodeStatus>());
  CLRVIS_RETURN_IF_ERROR(endpoints.AllMade());
  EmbedderNode* self = node.get();
  EmbedderLoop* loop = node->loop_.get();
  CLRVIS_RETURN_IF_ERROR(dds::AddGatedFrames(
      &node->take_, node->frames_.get(), node->requests_.get(), &node->gate_,
      [loop](const msg::LabelFrame& f) { loop->OnFrame(FromMessage(f)); },
      [loop, self](const msg::SampleRequest& r) { loop->OnRequest(FromMessage(r), self); }));
  CLRVIS_RETURN_IF_ERROR(node->take_.Add<msg::RewardModelWeights>(
      node->reward_weights_.get(), [loop](const msg::RewardModelWeights& w) {
        loop->OnRewardModel(w.version(), FromMessage(w));
      }));
  node->beacon_ = dds::StatusBeacon::Start(std::move(status), node->Report(),
                                           [loop](NodeReport* r) { loop->AddLiveProgress(r); });
  return node;
}

void EmbedderNode::Tick() {
  if (Status s = peers_->Check(); !s.ok() && loop_->fresh()) {
    stalled_ = s;  // Run() returns it: the node is made again with a new participant
    take_.Stop();
    return;
  }
  if (!loop_->Tick(this).ok()) take_.Stop();
  beacon_->Update(Report());
}

Status EmbedderNode::SendMap(const StateMap& map) { return maps_->Write(ToMessage(map)); }

void EmbedderNode::Building(const NodeReport& report) {
  NodeReport r = report;
  dds::AddPeerWaiting(*peers_, &r);
  beacon_->Update(std::move(r));
}

NodeReport EmbedderNode::Report() const {
  NodeReport r = loop_->Report();
  dds::AddPeerWaiting(*peers_, &r);
  if (!stalled_.ok()) {  // its last report: why it stops (its runner makes it again)
    r.health = Health::kDegraded;
    r.detail = "stopping: " + stalled_.message() + "; " + r.detail;
  }
  r.Add("foreign_samples", participant_->foreign_samples());
  r.Add("impersonations", gate_.impersonations());
  r.Add("foreign_frames", gate_.foreign());
  r.Add("held_frames", static_cast<uint64_t>(gate_.held()));
  return r;
}

Status EmbedderNode::Run(const std::atomic<bool>* stop_flag) {
  const Status ran = take_.Run(
      std::chrono::milliseconds(100), [this] { Tick(); }, stop_flag);
  NodeReport last = Report();
  last.health = Health::kStopping;
  beacon_->Update(std::move(last));
  beacon_->PublishNow();
  if (!stalled_.ok()) return stalled_;
  if (!loop_->failure().ok()) return loop_->failure();
  return ran;
}

}  // namespace clrvis
