#include "labeler/labeler_node.h"

#include <algorithm>
#include <cstdio>

#include "core/dds/feedback_msg.h"
#include "core/dds/map_msg.h"
#include "core/dds/role_endpoints.h"
#include "core/dds/sampling_msg.h"
#include "core/dds/weights_msg.h"

namespace clrvis {
namespace {

// participants the labeler makes, in all, for one stalled discovery after another
constexpr int kParticipants = 4;

}  // namespace

LabelerNode::~LabelerNode() {
  server_.reset();  // stops the HTTP threads before anything they use goes
  compare_server_.reset();
  beacon_.reset();
}

StatusOr<std::unique_ptr<LabelerNode>> LabelerNode::Create(const LabelerNodeOptions& o) {
  std::unique_ptr<LabelerNode> node(new LabelerNode(o));
  CLRVIS_ASSIGN_OR_RETURN(node->loop_, LabelerLoop::Create(o, &node->clock_));
  CLRVIS_RETURN_IF_ERROR(node->Connect(o.dds.discovery_restarts));
  if (o.config.kind == LabelerKind::kHuman && o.config.human.task == HumanTask::kCompare) {
    const HumanLabelerConfig& h = o.config.human;
    CLRVIS_ASSIGN_OR_RETURN(node->person_comparisons_,
                            PersonComparisons::Open(h.LogFile(), o.env, o.labeler_id));
    CompareServerOptions server;
    server.host = h.host;
    server.port = h.port;
    server.token = o.token.empty() ? h.token : o.token;
    server.allow_remote = h.allow_remote;
    LabelerNode* self = node.get();
    CLRVIS_ASSIGN_OR_RETURN(node->compare_server_,
                            HumanCompareServer::Start(server, [self](const PairAnswer& a) {
                              return self->TakeHumanAnswer(a);
                            }));
  } else if (o.config.kind == LabelerKind::kHuman) {
    const HumanLabelerConfig& h = o.config.human;
    CLRVIS_ASSIGN_OR_RETURN(node->ranking_log_, RankingLogWriter::Open(h.LogFile(), o.env));
    HumanServerOptions server;
    server.host = h.host;
    server.port = h.port;
    server.token = o.token.empty() ? h.token : o.token;
    server.allow_remote = h.allow_remote;
    server.labeler_id = o.labeler_id;
    LabelerNode* self = node.get();
    CLRVIS_ASSIGN_OR_RETURN(
        node->server_, HumanLabelServer::Start(
                           server, [self](const ClusterRanking& r, const StateObservations& s) {
                             return self->PublishHumanRanking(r, s);
                           }));
  }
  return node;
}

Status LabelerNode::Connect(int restarts) {
  beacon_.reset();
  take_.reset();  // the readers' conditions go before the readers
  comparisons_.reset();
  rankings_.reset();
  reward_weights_.reset();
  maps_.reset();
  frames_.reset();
  requests_.reset();
  peers_.reset();
  participant_.reset();
  dds::ParticipantOptions po = options_.dds;
  po.discovery_restarts = restarts;
  CLRVIS_ASSIGN_OR_RETURN(participant_, dds::Participant::Create(po));
  auto* p = participant_.get();
  // a person's page keeps its participant: an HTTP thread publishes the person's rankings
  const bool may_reconnect =
      options_.config.kind != LabelerKind::kHuman && restarts + 1 < kParticipants;
  CLRVIS_ASSIGN_OR_RETURN(auto endpoints, dds::RoleEndpoints::Of(p, "labeler"));
  peers_ =
      dds::WatchPeersOf(p, endpoints.role(), may_reconnect ? po.discovery_deadline_s : 0, &clock_);
  CLRVIS_ASSIGN_OR_RETURN(frames_, endpoints.MakeReader<msg::LabelFrame>());
  CLRVIS_ASSIGN_OR_RETURN(maps_, endpoints.MakeReader<msg::StateMap>());
  CLRVIS_ASSIGN_OR_RETURN(reward_weights_, endpoints.MakeReader<msg::RewardModelWeights>());
  CLRVIS_ASSIGN_OR_RETURN(rankings_, endpoints.MakeWriter<msg::ClusterRanking>());
  CLRVIS_ASSIGN_OR_RETURN(comparisons_, endpoints.MakeWriter<msg::Comparisons>());
  CLRVIS_ASSIGN_OR_RETURN(requests_, endpoints.MakeReader<msg::SampleRequest>());
  CLRVIS_ASSIGN_OR_RETURN(auto status, endpoints.MakeWriter<msg::NodeStatus>());
  CLRVIS_RETURN_IF_ERROR(endpoints.AllMade());
  take_ = std::make_unique<dds::TakeLoop>();
  LabelerLoop* loop = loop_.get();
  CLRVIS_RETURN_IF_ERROR(
      dds::AddGatedFrames(take_.get(), frames_.get(), requests_.get(), &gate_,
                          [loop](const msg::LabelFrame& f) { loop->OnFrame(FromMessage(f)); }));
  CLRVIS_RETURN_IF_ERROR(take_->Add<msg::StateMap>(
      maps_.get(), [loop](const msg::StateMap& m) { loop->OnMap(FromMessage(m)); }));
  CLRVIS_RETURN_IF_ERROR(take_->Add<msg::RewardModelWeights>(
      reward_weights_.get(),
      [loop](const msg::RewardModelWeights& w) { loop->OnRewardModel(FromMessage(w)); }));
  beacon_ = dds::StatusBeacon::Start(std::move(status), Report());
  // the last answer again: the old participant's history went with it
  if (loop_->last_ranking()) {
    CLRVIS_RETURN_IF_ERROR(rankings_->Write(ToMessage(*loop_->last_ranking())));
  }
  if (loop_->last_comparisons()) {
    CLRVIS_RETURN_IF_ERROR(comparisons_->Write(ToMessage(*loop_->last_comparisons())));
  }
  return Status::Ok();
}

void LabelerNode::Tick() {
  if (Status s = peers_->Check(); !s.ok()) {
    stalled_ = s;  // Run() makes a new participant, keeping what the loop holds
    take_->Stop();
    return;
  }
  {
    std::lock_guard<std::mutex> lock(log_failure_mutex_);
    // the person was told (HTTP 500) and the log takes nothing more: stop with the reason
    if (!log_failure_.ok()) loop_->Fail(log_failure_);
  }
  if (!loop_->Tick(this).ok()) take_->Stop();
  beacon_->Update(Report());
}

Status LabelerNode::SendRanking(const ClusterRanking& ranking) {
  return rankings_->Write(ToMessage(ranking));
}

Status LabelerNode::SendComparisons(const ComparisonSet& set) {
  return comparisons_->Write(ToMessage(set));
}

Status LabelerNode::ShowToPerson(uint32_t round, std::vector<HumanMapState> states) {
  server_->SetMap(round, std::move(states));
  // the address without the token: this goes into the labeler's log
  std::printf("labeler: round %u is on the page: %s\n", round, server_->Address().c_str());
  std::fflush(stdout);
  return Status::Ok();
}

Status LabelerNode::ShowPairsToPerson(uint32_t round,
                                      std::vector<std::pair<uint64_t, uint64_t>> pairs,
                                      std::unordered_map<uint64_t, ComparedState> states) {
  CLRVIS_ASSIGN_OR_RETURN(PersonComparisons::Shown shown, person_comparisons_->Show(round, pairs));
  const size_t count = pairs.size();
  compare_server_->SetPairs(round, std::move(pairs), std::move(states), shown.answered);
  if (shown.complete) return PublishPersonsComparisons(*shown.complete);  // answered before
  std::printf("labeler: round %u: %zu pairs are on the page (%zu answered before): %s\n", round,
              count, shown.answered.size(), compare_server_->Address().c_str());
  std::fflush(stdout);
  return Status::Ok();
}

// Called on an HTTP thread, one answer at a time: first to disk, then (the round's last) to DDS.
Status LabelerNode::TakeHumanAnswer(const PairAnswer& answer) {
  auto taken = person_comparisons_->Take(answer);
  if (!taken.ok()) {
    std::lock_guard<std::mutex> lock(log_failure_mutex_);
    log_failure_ = Status(taken.status().code(), "round " + std::to_string(answer.round) +
                                                     ": a person's answer could not be logged: " +
                                                     taken.status().message());
    return taken.status();
  }
  if (!taken->has_value()) return Status::Ok();
  return PublishPersonsComparisons(**taken);
}

Status LabelerNode::PublishPersonsComparisons(const ComparisonSet& set) {
  ranked_round_ = std::max<int64_t>(ranked_round_.load(), set.round);
  CLRVIS_RETURN_IF_ERROR(comparisons_->Write(ToMessage(set)));
  std::printf("labeler: round %u compared by a person: %zu comparisons, %.1f s\n", set.round,
              set.pairs.size(), set.human_seconds);
  std::fflush(stdout);
  return Status::Ok();
}

// Called on an HTTP thread, one ranking at a time: first to disk, then to DDS.
Status LabelerNode::PublishHumanRanking(const ClusterRanking& r, const StateObservations& states) {
  if (Status logged = ranking_log_->Append(r, states); !logged.ok()) {
    std::lock_guard<std::mutex> lock(log_failure_mutex_);
    log_failure_ =
        Status(logged.code(), "round " + std::to_string(r.round) +
                                  ": a person's ranking could not be logged: " + logged.message());
    return logged;
  }
  ++rankings_logged_;
  ranked_round_ = std::max<int64_t>(ranked_round_.load(), r.round);
  CLRVIS_RETURN_IF_ERROR(rankings_->Write(ToMessage(r)));
  std::printf("labeler: round %u ranked by a person: %zu clusters, %.1f s\n", r.round,
              r.clusters.size(), r.human_seconds);
  std::fflush(stdout);
  return Status::Ok();
}

NodeReport LabelerNode::Report() const {
  const PersonProgress person{
      ranked_round_.load(),
      person_comparisons_ ? person_comparisons_->answers_logged() : rankings_logged_.load(),
      page_port()};
  NodeReport r = loop_->Report(page_port() > 0 ? &person : nullptr);
  dds::AddPeerWaiting(*peers_, &r);
  r.Add("impersonations", gate_.impersonations());
  r.Add("foreign_frames", gate_.foreign());
  r.Add("held_frames", static_cast<uint64_t>(gate_.held()));
  r.Add("foreign_samples", participant_->foreign_samples());
  return r;
}

Status LabelerNode::Run(const std::atomic<bool>* stop_flag) {
  Status ran;
  for (;;) {
    stalled_ = Status::Ok();
    ran = take_->Run(
        std::chrono::milliseconds(100), [this] { Tick(); }, stop_flag);
    const bool stop = stop_flag != nullptr && stop_flag->load();
    if (stalled_.ok() || !ran.ok() || !loop_->failure().ok() || stop) break;
    // a new participant, the frames and answers the loop holds kept
    const int restarts = peers_->restarts() + 1;
    const int wait_s = dds::BackOffSeconds(restarts);
    std::printf("labeler: %s; a new participant in %d s (what it holds stays)\n",
                stalled_.message().c_str(), wait_s);
    std::fflush(stdout);
    dds::SleepUnless(wait_s, stop_flag);
    CLRVIS_RETURN_IF_ERROR(Connect(restarts));
  }
  NodeReport last = Report();
  last.health = loop_->failure().ok() && ran.ok() ? Health::kStopping : Health::kDegraded;
  beacon_->Update(std::move(last));
  beacon_->PublishNow();
  CLRVIS_RETURN_IF_ERROR(ran);
  return loop_->failure();
}

}  // namespace clrvis
