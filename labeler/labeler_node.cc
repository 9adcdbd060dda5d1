#include "labeler/labeler_node.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/dds/feedback_msg.h"

namespace clrvis {

LabelerNode::LabelerNode(const LabelerNodeOptions& options)
    : options_(options), rng_(options.seed) {}

LabelerNode::~LabelerNode() {
  server_.reset();  // stops the HTTP threads before anything they use goes
  if (log_fd_ >= 0) ::close(log_fd_);
}

StatusOr<std::unique_ptr<LabelerNode>> LabelerNode::Create(const LabelerNodeOptions& o) {
  CLRVIS_RETURN_IF_ERROR(o.config.Validate("labeler options"));
  std::unique_ptr<LabelerNode> node(new LabelerNode(o));
  if (o.config.kind == "drlhp" && o.config.drlhp.mode == "schedule") {
    CLRVIS_ASSIGN_OR_RETURN(node->schedule_, DrlhpSchedule(o.config.drlhp.schedule));
  }
  CLRVIS_ASSIGN_OR_RETURN(node->participant_, dds::Participant::Create(o.dds));
  if (o.config.kind == "human") {
    const HumanLabelerConfig& h = o.config.human;
    node->log_fd_ = ::open(h.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (node->log_fd_ < 0) {
      return IoError("cannot open '" + h.log_file + "': " + std::strerror(errno));
    }
    HumanServerOptions server;
    server.host = h.host;
    server.port = h.port;
    server.token = h.token;
    server.static_dir = h.static_dir;
    server.labeler_id = o.labeler_id;
    LabelerNode* self = node.get();
    CLRVIS_ASSIGN_OR_RETURN(node->server_,
                            HumanLabelServer::Start(server, [self](const ClusterRanking& r) {
                              return self->PublishHumanRanking(r);
                            }));
  }
  auto* p = node->participant_.get();
  CLRVIS_ASSIGN_OR_RETURN(node->frames_, dds::Reader<msg::LabelFrame>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->maps_, dds::Reader<msg::StateMap>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->rankings_, dds::Writer<msg::ClusterRanking>::Create(p));
  CLRVIS_ASSIGN_OR_RETURN(node->comparisons_, dds::Writer<msg::Comparisons>::Create(p));
  LabelerNode* self = node.get();
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::LabelFrame>(
      node->frames_.get(), [self](const msg::LabelFrame& f) { self->OnFrame(f); }));
  CLRVIS_RETURN_IF_ERROR(node->loop_.Add<msg::StateMap>(
      node->maps_.get(), [self](const msg::StateMap& m) { self->OnMap(m); }));
  return node;
}

void LabelerNode::OnFrame(const msg::LabelFrame& frame) {
  if (!std::isfinite(frame.oracle_reward())) return;  // malformed: never applied
  Known k{frame.iteration(), frame.oracle_reward(), {}};
  if (server_) k.png = frame.image_png();
  known_[frame.state_id()] = std::move(k);
}

void LabelerNode::OnMap(const msg::StateMap& map) {
  if (static_cast<int64_t>(map.iteration()) <= last_iteration_) return;  // old or repeated
  if (map.xy().size() != 2 * map.state_ids().size() || map.state_ids().empty()) return;
  pending_ = std::make_unique<msg::StateMap>(map);
  pending_since_ = std::chrono::steady_clock::now();
}

void LabelerNode::MaybeAnswer() {
  if (!pending_) return;
  size_t known = 0;
  for (uint64_t id : pending_->state_ids()) known += known_.count(id);
  const bool all = known == pending_->state_ids().size();
  const bool waited = std::chrono::steady_clock::now() - pending_since_ >=
                      std::chrono::duration<double>(options_.config.frame_timeout_s);
  if (!all && !waited) return;
  if (!all) {
    std::printf("labeler: round %u: frames of %zu of %zu mapped states never came; labelling "
                "the rest\n",
                pending_->iteration(), pending_->state_ids().size() - known,
                pending_->state_ids().size());
  }
  const std::unique_ptr<msg::StateMap> map = std::move(pending_);
  last_iteration_ = map->iteration();
  if (Status s = server_ ? ShowToHuman(*map) : Answer(*map); !s.ok()) {
    // the learner waits for this round's feedback, so going on would stall the run: stop with
    // the reason instead (`clrvis run` then stops the run and names this log)
    failure_ = Status(s.code(), "round " + std::to_string(map->iteration()) +
                                    " cannot be labelled: " + s.message());
    loop_.Stop();
    return;
  }
  // forget the rewards of rounds before this one
  for (auto it = known_.begin(); it != known_.end();) {
    it = it->second.iteration < map->iteration() ? known_.erase(it) : std::next(it);
  }
}

Status LabelerNode::Answer(const msg::StateMap& map) {
  const LabelerConfig& c = options_.config;
  std::vector<MapPoint> points;
  for (size_t i = 0; i < map.state_ids().size(); ++i) {
    auto it = known_.find(map.state_ids()[i]);
    if (it == known_.end()) continue;
    points.push_back({map.state_ids()[i], map.xy()[2 * i], map.xy()[2 * i + 1],
                      it->second.oracle});
  }
  if (c.kind == "simulated") {
    CLRVIS_ASSIGN_OR_RETURN(ClusterRanking ranking,
                            SimulatedHumanRanking(points, c.simulated_human, map.iteration(),
                                                  options_.labeler_id));
    CLRVIS_RETURN_IF_ERROR(rankings_->Write(ToMessage(ranking)));
    std::printf("labeler: round %u ranked %zu clusters (%lld implied comparisons), %.0f s\n",
                map.iteration(), ranking.clusters.size(),
                static_cast<long long>(ranking.NumImpliedComparisons()), ranking.human_seconds);
  } else {
    int64_t count = 0;
    if (c.drlhp.mode == "equal_time") {
      count = EqualTimeComparisons(c.drlhp.clrvis_seconds_per_round,
                                   c.drlhp.seconds_per_comparison);
    } else {
      // by the map's round, not by how many maps this process answered: a labeler restarted
      // with a resumed run starts at a later round
      const size_t round = map.iteration();
      count = round < schedule_.size() ? schedule_[round] : 0;
    }
    if (count < 1) {  // the learner would wait for them (configs with such rounds are refused)
      return FailedPrecondition("the DRLHP schedule gives round " +
                                std::to_string(map.iteration()) + " no comparisons");
    }
    std::vector<LabeledState> states;
    for (const MapPoint& p : points) states.push_back({p.state_id, p.oracle_reward});
    CLRVIS_ASSIGN_OR_RETURN(ComparisonSet set,
                            DrlhpLabel(states, count, c.drlhp.teacher,
                                       c.drlhp.seconds_per_comparison, map.iteration(),
                                       options_.labeler_id, &rng_));
    CLRVIS_RETURN_IF_ERROR(comparisons_->Write(ToMessage(set)));
    std::printf("labeler: round %u: %zu DRLHP comparisons, %.0f s\n", map.iteration(),
                set.pairs.size(), set.human_seconds);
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
                      it->second.png});
  }
  server_->SetMap(map.iteration(), std::move(states));
  std::printf("labeler: round %u is on the page: %s\n", map.iteration(), server_->Url().c_str());
  std::fflush(stdout);
  ++answered_;
  return Status::Ok();
}

// Called on an HTTP thread, one ranking at a time: first to disk (fsync), then to DDS.
Status LabelerNode::PublishHumanRanking(const ClusterRanking& r) {
  std::lock_guard<std::mutex> lock(log_mutex_);
  const std::string line = nlohmann::json{{"iteration", r.iteration},
                                          {"env", options_.env},
                                          {"labeler_id", r.labeler_id},
                                          {"human_seconds", r.human_seconds},
                                          {"clusters", r.clusters}}
                               .dump() +
                           "\n";
  if (::write(log_fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size()) ||
      ::fdatasync(log_fd_) != 0) {
    return IoError("cannot append the ranking to '" + options_.config.human.log_file +
                   "': " + std::strerror(errno));
  }
  CLRVIS_RETURN_IF_ERROR(rankings_->Write(ToMessage(r)));
  std::printf("labeler: round %u ranked by a person: %zu clusters, %.1f s\n", r.iteration,
              r.clusters.size(), r.human_seconds);
  std::fflush(stdout);
  return Status::Ok();
}

Status LabelerNode::Run(const std::atomic<bool>* stop_flag) {
  CLRVIS_RETURN_IF_ERROR(
      loop_.Run(std::chrono::milliseconds(100), [this] { MaybeAnswer(); }, stop_flag));
  return failure_;
}

}  // namespace clrvis
