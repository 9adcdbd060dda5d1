#include "labeler/human_server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "labeler/web_assets.h"

namespace clrvis {
namespace {

void Reply(httplib::Response& res, int status, const std::string& reason) {
  GuardedHttpServer::Reply(res, status, reason);
}

}  // namespace

HumanLabelServer::HumanLabelServer(const HumanServerOptions& options, RankingSink sink)
    : options_(options), sink_(std::move(sink)) {}

StatusOr<std::unique_ptr<HumanLabelServer>> HumanLabelServer::Start(
    const HumanServerOptions& options, RankingSink on_ranking) {
  std::unique_ptr<HumanLabelServer> s(new HumanLabelServer(options, std::move(on_ranking)));
  GuardedServerOptions http;
  http.what = "the labeling page";
  http.cookie_role = "labeler";
  http.host = options.host;
  http.port = options.port;
  http.token = options.token;
  http.allow_remote = options.allow_remote;
  http.allow_remote_how = "labeler.human.allow_remote: true";
  http.max_body_bytes = options.max_body_bytes;
  CLRVIS_ASSIGN_OR_RETURN(s->http_, GuardedHttpServer::Create(http));
  s->options_.token = s->http_->token();
  s->Routes();
  CLRVIS_RETURN_IF_ERROR(s->http_->Listen());
  return s;
}

HumanLabelServer::~HumanLabelServer() { http_.reset(); }

std::string HumanLabelServer::Url() const { return http_->Url(); }

std::string HumanLabelServer::Address() const { return http_->Address(); }

HumanLabelServer::Counters HumanLabelServer::counters() const {
  const GuardedHttpServer::Counters http = http_->counters();
  std::lock_guard<std::mutex> lock(mutex_);
  Counters c = counters_;
  c.unauthorised = http.unauthorised;
  c.forbidden = http.forbidden;
  return c;
}

void HumanLabelServer::SetMap(uint32_t round, std::vector<HumanMapState> states) {
  nlohmann::json ids = nlohmann::json::array(), xy = nlohmann::json::array();
  std::unordered_map<std::string, size_t> index;
  for (size_t i = 0; i < states.size(); ++i) {
    ids.push_back(states[i].id);
    xy.push_back(states[i].x);
    xy.push_back(states[i].y);
    index[states[i].id] = i;
  }
  std::string json = nlohmann::json{{"round", round}, {"ids", ids}, {"xy", xy}}.dump();
  std::lock_guard<std::mutex> lock(mutex_);
  has_map_ = true;
  round_ = round;
  states_ = std::move(states);
  index_ = std::move(index);
  map_json_ = std::move(json);
  map_served_ = false;
  answered_ = false;
}

std::pair<int, std::string> HumanLabelServer::Parse(const std::string& body, ClusterRanking* out) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(body);
  } catch (const nlohmann::json::exception&) {
    return {400, "the body is not JSON"};
  }
  if (!j.is_object() || !j.contains("round") || !j["round"].is_number_unsigned() ||
      !j.contains("clusters") || !j["clusters"].is_array() || !j.contains("seconds") ||
      !j["seconds"].is_number()) {
    return {400, "expected {\"round\": n, \"clusters\": [[id, ...], ...], \"seconds\": s}"};
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!has_map_) return {409, "there is no map to rank yet"};
  if (j["round"].get<uint64_t>() != round_) {
    return {409, "the ranking is for round " + j["round"].dump() + ", the map on display is " +
                     std::to_string(round_)};
  }
  if (answered_) return {409, "round " + std::to_string(round_) + " is already ranked"};
  out->round = round_;
  out->labeler_id = options_.labeler_id;
  out->labeler_kind = "human";
  for (const auto& cluster : j["clusters"]) {
    if (!cluster.is_array()) return {400, "each cluster must be a list of state ids"};
    std::vector<uint64_t> ids;
    for (const auto& id : cluster) {
      if (!id.is_string()) return {400, "state ids must be strings"};
      const std::string s = id.get<std::string>();
      auto it = index_.find(s);
      if (it == index_.end()) return {422, "state " + s + " is not on this round's map"};
      ids.push_back(std::stoull(s));
    }
    out->clusters.push_back(std::move(ids));
  }
  const double seconds = j["seconds"].get<double>();
  const double elapsed =
      map_served_
          ? std::chrono::duration<double>(std::chrono::steady_clock::now() - first_served_).count()
          : 0.0;
  // the page's clock starts when it shows the map, after the server sent it: it cannot be
  // ahead of the server's by more than a moment
  if (!map_served_ || !(seconds > 0) || seconds > elapsed + 5.0) {
    return {422, "seconds " + std::to_string(seconds) + " do not fit the " +
                     std::to_string(elapsed) + " s since the map was served"};
  }
  out->human_seconds = seconds;
  if (Status s = out->Validate(); !s.ok()) return {422, s.message()};
  return {0, ""};
}

void HumanLabelServer::Routes() {
  httplib::Server& server = http_->http();
  auto authorised = [this](const httplib::Request& req, httplib::Response& res) {
    return http_->Authorised(req, res,
                             "open the page with the link the labeler printed (its token)");
  };
  server.Get("/api/task", [authorised](const httplib::Request& req, httplib::Response& res) {
    if (!authorised(req, res)) return;
    res.set_content(R"({"task":"rank"})", "application/json");
  });
  server.Get("/api/map", [this, authorised](const httplib::Request& req, httplib::Response& res) {
    if (!authorised(req, res)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!has_map_) return Reply(res, 404, "there is no map yet");
    if (!map_served_) {
      map_served_ = true;
      first_served_ = std::chrono::steady_clock::now();
    }
    res.set_content(map_json_, "application/json");
  });
  server.Get(R"(/api/image/(\d+))",
             [this, authorised](const httplib::Request& req, httplib::Response& res) {
               if (!authorised(req, res)) return;
               std::lock_guard<std::mutex> lock(mutex_);
               auto it = index_.find(req.matches[1].str());
               if (it == index_.end()) return Reply(res, 404, "no such state on this round's map");
               const auto& png = states_[it->second].png;
               res.set_content(reinterpret_cast<const char*>(png.data()), png.size(), "image/png");
             });
  server.Post(
      "/api/ranking", [this, authorised](const httplib::Request& req, httplib::Response& res) {
        if (!authorised(req, res)) return;
        if (!http_->FromThePage(req, res, "a ranking")) return;
        ClusterRanking ranking;
        const auto [status, reason] = Parse(req.body, &ranking);
        if (status != 0) {
          std::lock_guard<std::mutex> lock(mutex_);
          ++counters_.rejected;
          return Reply(res, status, reason);
        }
        std::lock_guard<std::mutex> sink_lock(sink_mutex_);
        StateObservations ranked;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (answered_ || round_ != ranking.round) {
            ++counters_.rejected;
            return Reply(res, 409, "round " + std::to_string(ranking.round) + " is already ranked");
          }
          for (const auto& cluster : ranking.clusters) {
            for (uint64_t id : cluster) ranked[id] = states_[index_.at(std::to_string(id))].state;
          }
        }
        if (Status s = sink_(ranking, ranked); !s.ok()) return Reply(res, 500, s.message());
        std::lock_guard<std::mutex> lock(mutex_);
        answered_ = true;
        ++counters_.accepted;
        res.set_content(nlohmann::json{{"accepted", true},
                                       {"clusters", ranking.clusters.size()},
                                       {"implied_comparisons", ranking.NumImpliedComparisons()}}
                            .dump(),
                        "application/json");
      });
  http_->ServePage(FindLabelingPageAsset);
}

}  // namespace clrvis
