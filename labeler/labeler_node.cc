#include "labeler/labeler_node.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <thread>

#include "core/dds/feedback_msg.h"
#include "core/dds/roles.h"
#include "core/random.h"
#include "core/task_spec.h"

namespace clrvis {
namespace {

// participants the labeler makes, in all, for one stalled discovery after another
constexpr int kParticipants = 4;

}  // namespace

LabelerNode::LabelerNode(const LabelerNodeOptions& options) : options_(options) {}

LabelerNode::~LabelerNode() {
  server_.reset();  // stops the HTTP threads before anything they use goes
  beacon_.reset();
}

StatusOr<std::unique_ptr<LabelerNode>> LabelerNode::Create(const LabelerNodeOptions& o) {
  CLRVIS_RETURN_IF_ERROR(o.config.Validate("labeler options"));
  std::unique_ptr<LabelerNode> node(new LabelerNode(o));
  if (!o.env.empty()) {
    CLRVIS_ASSIGN_OR_RETURN(const TaskSpec* task, FindTask(o.env));
    node->obs_dim_ = static_cast<size_t>(task->obs_dim);
  }
  if (o.config.kind == LabelerKind::kDrlhp && o.config.drlhp.mode == DrlhpMode::kSchedule) {
    CLRVIS_ASSIGN_OR_RETURN(node->schedule_, DrlhpSchedule(o.config.drlhp.schedule));
  }
  CLRVIS_RETURN_IF_ERROR(node->Connect(o.dds.discovery_restarts));
  if (o.config.kind == LabelerKind::kHuman) {
    const HumanLabelerConfig& h = o.config.human;
    CLRVIS_ASSIGN_OR_RETURN(node->ranking_log_, RankingLogWriter::Open(h.log_file, o.env));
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
  loop_.reset();  // the readers' conditions go before the readers
  comparisons_.reset();
  rankings_.reset();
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
  peers_ = dds::WatchPeersOf(p, "labeler", may_reconnect ? po.discovery_deadline_s : 0, &clock_);
  CLRVIS_ASSIGN_OR_RETURN(frames_, dds::Reader<msg::LabelFrame>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(maps_, dds::Reader<msg::StateMap>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(rankings_, dds::Writer<msg::ClusterRanking>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(comparisons_, dds::Writer<msg::Comparisons>::Create(p));
  loop_ = std::make_unique<dds::TakeLoop>();
  CLRVIS_ASSIGN_OR_RETURN(requests_, dds::Reader<msg::SampleRequest>::Create(p));
  // an actor's frames of the slots it was dealt, under the certificate the learner holds its
  // id bound to (core/frame_gate.h)
  CLRVIS_RETURN_IF_ERROR(dds::AddGatedFrames(loop_.get(), frames_.get(), requests_.get(), &gate_,
                                             [this](const msg::LabelFrame& f) { OnFrame(f); }));
  CLRVIS_RETURN_IF_ERROR(
      loop_->Add<msg::StateMap>(maps_.get(), [this](const msg::StateMap& m) { OnMap(m); }));
  CLRVIS_ASSIGN_OR_RETURN(beacon_, dds::StatusBeacon::Start(p, Report()));
  // the last answer again: the old participant's history went with it
  if (last_ranking_) CLRVIS_RETURN_IF_ERROR(rankings_->Write(*last_ranking_));
  if (last_comparisons_) CLRVIS_RETURN_IF_ERROR(comparisons_->Write(*last_comparisons_));
  return Status::Ok();
}

void LabelerNode::OnFrame(const msg::LabelFrame& frame) {
  bool finite = std::isfinite(frame.oracle_reward());
  for (float x : frame.state()) finite = finite && std::isfinite(x);
  if (!finite || frame.state().empty() || (obs_dim_ != 0 && frame.state().size() != obs_dim_)) {
    ++malformed_frames_;  // never applied
    return;
  }
  Known k{frame.round(), frame.oracle_reward(), {}, {}};
  if (server_) {
    k.png = frame.image_png();
    k.state = frame.state();
  }
  known_[frame.state_id()] = std::move(k);
}

void LabelerNode::OnMap(const msg::StateMap& map) {
  if (static_cast<int64_t>(map.round()) <= last_round_) return;  // old or repeated
  // a DRLHP labeler compares states and needs no positions: the embedder sends it none
  const bool positions = map.xy().size() == 2 * map.state_ids().size();
  const bool states_only = map.xy().empty() && options_.config.kind == LabelerKind::kDrlhp;
  if (map.state_ids().empty() || !(positions || states_only)) {
    ++malformed_maps_;
    return;
  }
  pending_ = std::make_unique<msg::StateMap>(map);
  pending_since_ = std::chrono::steady_clock::now();
}

void LabelerNode::MaybeAnswer() {
  if (Status s = peers_->Check(); !s.ok()) {
    stalled_ = s;  // Run() makes a new participant, keeping what this node holds
    loop_->Stop();
    return;
  }
  Label();
  beacon_->Update(Report());
}

void LabelerNode::Label() {
  {
    std::lock_guard<std::mutex> lock(log_failure_mutex_);
    if (!log_failure_.ok()) {
      // the person was told (HTTP 500) and the log takes nothing more: stop with the reason
      failure_ = log_failure_;
      loop_->Stop();
      return;
    }
  }
  if (!pending_) return;
  size_t known = 0;
  for (uint64_t id : pending_->state_ids()) known += known_.count(id);
  const bool all = known == pending_->state_ids().size();
  const bool waited = std::chrono::steady_clock::now() - pending_since_ >=
                      std::chrono::duration<double>(options_.config.frame_timeout_s);
  if (!all && !waited) return;
  degraded_.clear();
  if (!all) {
    degraded_ = "round " + std::to_string(pending_->round()) + " was labelled without " +
                std::to_string(pending_->state_ids().size() - known) + " of its " +
                std::to_string(pending_->state_ids().size()) + " frames (they never came)";
    std::printf(
        "labeler: round %u: frames of %zu of %zu mapped states never came; labelling "
        "the rest\n",
        pending_->round(), pending_->state_ids().size() - known, pending_->state_ids().size());
  }
  const std::unique_ptr<msg::StateMap> map = std::move(pending_);
  last_round_ = map->round();
  if (Status s = server_ ? ShowToHuman(*map) : Answer(*map); !s.ok()) {
    // the learner waits for this round's feedback, so going on would stall the run: stop with
    // the reason instead (`clrvis run` then stops the run and names this log)
    failure_ = Status(
        s.code(), "round " + std::to_string(map->round()) + " cannot be labelled: " + s.message());
    loop_->Stop();
    return;
  }
  // forget the rewards of rounds before this one
  for (auto it = known_.begin(); it != known_.end();) {
    it = it->second.round < map->round() ? known_.erase(it) : std::next(it);
  }
}

Status LabelerNode::Answer(const msg::StateMap& map) {
  const LabelerConfig& c = options_.config;
  std::vector<MapPoint> points;
  for (size_t i = 0; i < map.state_ids().size(); ++i) {
    auto it = known_.find(map.state_ids()[i]);
    if (it == known_.end()) continue;
    const bool placed = !map.xy().empty();
    points.push_back({map.state_ids()[i], placed ? map.xy()[2 * i] : 0.f,
                      placed ? map.xy()[2 * i + 1] : 0.f, it->second.oracle});
  }
  if (c.kind == LabelerKind::kSimulated) {
    CLRVIS_ASSIGN_OR_RETURN(
        ClusterRanking ranking,
        SimulatedHumanRanking(points, c.simulated_human, map.round(), options_.labeler_id));
    last_ranking_ = ToMessage(ranking);
    CLRVIS_RETURN_IF_ERROR(rankings_->Write(*last_ranking_));
    std::printf("labeler: round %u ranked %zu clusters (%lld implied comparisons), %.0f s\n",
                map.round(), ranking.clusters.size(),
                static_cast<long long>(ranking.NumImpliedComparisons()), ranking.human_seconds);
  } else {
    int64_t count = 0;
    if (c.drlhp.mode == DrlhpMode::kEqualTime) {
      count =
          EqualTimeComparisons(c.drlhp.clrvis_seconds_per_round, c.drlhp.seconds_per_comparison);
    } else {
      // by the map's round, not by how many maps this process answered: a labeler restarted
      // with a resumed run starts at a later round
      const size_t round = map.round();
      count = round < schedule_.size() ? schedule_[round] : 0;
    }
    if (count < 1) {  // the learner would wait for them (configs with such rounds are refused)
      return FailedPrecondition("the DRLHP schedule gives round " + std::to_string(map.round()) +
                                " no comparisons");
    }
    std::vector<LabeledState> states;
    for (const MapPoint& p : points) states.push_back({p.state_id, p.oracle_reward});
    // the round's own stream: a restarted labeler draws the pairs one that never stopped would
    std::mt19937_64 rng(SeedOf(options_.seed, "drlhp", {map.round()}));
    CLRVIS_ASSIGN_OR_RETURN(ComparisonSet set, DrlhpLabel(states, count, c.drlhp.teacher,
                                                          c.drlhp.seconds_per_comparison,
                                                          map.round(), options_.labeler_id, &rng));
    last_comparisons_ = ToMessage(set);
    CLRVIS_RETURN_IF_ERROR(comparisons_->Write(*last_comparisons_));
    std::printf("labeler: round %u: %zu DRLHP comparisons, %.0f s\n", map.round(), set.pairs.size(),
                set.human_seconds);
  }
  std::fflush(stdout);
  ++answered_;
  return Status::Ok();
}

Status LabelerNode::ShowToHuman(const msg::StateMap& map) {
  std::vector<HumanMapState> states;
  for (size_t i = 0; i < map.state_ids().size(); ++i) {
    auto it = known_.find(map.state_ids()[i]);
    if (it == known_.end()) continue;
    states.push_back({std::to_string(map.state_ids()[i]), map.xy()[2 * i], map.xy()[2 * i + 1],
                      it->second.png, it->second.state});
  }
  server_->SetMap(map.round(), std::move(states));
  shown_round_ = map.round();
  shown_since_ = std::chrono::system_clock::now();
  // the address without the token: this goes into the labeler's log
  std::printf("labeler: round %u is on the page: %s\n", map.round(), server_->Address().c_str());
  std::fflush(stdout);
  ++answered_;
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
  NodeReport r;
  r.role = "labeler";
  r.node_id = options_.labeler_id;
  r.round = last_round_ < 0 ? 0 : static_cast<uint32_t>(last_round_);
  r.health = Health::kOk;
  uint64_t waiting_for_person_s = 0;
  if (pending_) {
    size_t known = 0;
    for (uint64_t id : pending_->state_ids()) known += known_.count(id);
    const size_t missing = pending_->state_ids().size() - known;
    r.detail = "round " + std::to_string(pending_->round()) + "'s map: waiting for " +
               std::to_string(missing) + " of its " + std::to_string(pending_->state_ids().size()) +
               " frames";
    if (std::chrono::steady_clock::now() - pending_since_ > std::chrono::seconds(5)) {
      r.health = Health::kDegraded;
    }
  } else if (server_ && shown_round_ >= 0 && ranked_round_.load() < shown_round_) {
    const auto since = std::chrono::system_clock::to_time_t(shown_since_);
    char when[32];
    std::strftime(when, sizeof(when), "%H:%M:%S", std::localtime(&since));
    waiting_for_person_s = static_cast<uint64_t>(std::max<int64_t>(
        0, std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now() -
                                                            shown_since_)
               .count()));
    r.detail = "round " + std::to_string(shown_round_) +
               " is on the page: waiting for a person since " + when;
  } else {
    r.detail = last_round_ < 0
                   ? "waiting for the first map"
                   : "round " + std::to_string(last_round_) + " answered; waiting for the next map";
  }
  if (!degraded_.empty()) {
    r.health = Health::kDegraded;
    r.detail = degraded_ + "; " + r.detail;
  }
  if (!failure_.ok()) {
    r.health = Health::kDegraded;
    r.detail = failure_.message();
  }
  r.Add("maps_answered", static_cast<uint64_t>(answered_));
  dds::AddPeerWaiting(*peers_, &r);
  r.Add("malformed_maps", malformed_maps_);
  r.Add("malformed_frames", malformed_frames_);
  r.Add("known_frames", known_.size());
  r.Add("impersonations", gate_.impersonations());
  r.Add("foreign_frames", gate_.foreign());
  r.Add("held_frames", static_cast<uint64_t>(gate_.held()));
  r.Add("foreign_samples", participant_->foreign_samples());
  if (server_) {
    r.Add("rankings_logged", rankings_logged_.load());
    r.Add("waiting_for_person_s", waiting_for_person_s);
  }
  return r;
}

Status LabelerNode::Run(const std::atomic<bool>* stop_flag) {
  Status ran;
  for (;;) {
    stalled_ = Status::Ok();
    ran = loop_->Run(
        std::chrono::milliseconds(100), [this] { MaybeAnswer(); }, stop_flag);
    const bool stop = stop_flag != nullptr && stop_flag->load();
    if (stalled_.ok() || !ran.ok() || !failure_.ok() || stop) break;
    // a new participant, the frames and answers it holds kept
    const int restarts = peers_->restarts() + 1;
    const int wait_s = dds::BackOffSeconds(restarts);
    std::printf("labeler: %s; a new participant in %d s (what it holds stays)\n",
                stalled_.message().c_str(), wait_s);
    std::fflush(stdout);
    dds::SleepUnless(wait_s, stop_flag);
    CLRVIS_RETURN_IF_ERROR(Connect(restarts));
  }
  NodeReport last = Report();
  last.health = failure_.ok() && ran.ok() ? Health::kStopping : Health::kDegraded;
  beacon_->Update(std::move(last));
  beacon_->PublishNow();
  CLRVIS_RETURN_IF_ERROR(ran);
  return failure_;
}

}  // namespace clrvis
