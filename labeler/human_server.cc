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
  res.status = status;
  res.set_content(nlohmann::json{{"error", reason}}.dump(), "application/json");
}

}  // namespace

HumanLabelServer::HumanLabelServer(const HumanServerOptions& options, RankingSink sink)
    : options_(options), sink_(std::move(sink)), server_(std::make_unique<httplib::Server>()) {}

StatusOr<std::unique_ptr<HumanLabelServer>> HumanLabelServer::Start(
    const HumanServerOptions& options, RankingSink on_ranking) {
  if (!IsLoopbackHost(options.host) && !options.allow_remote) {
    return InvalidArgument("the labeling page would listen on '" + options.host +
                           "', which other machines can reach, over plaintext HTTP: set "
                           "labeler.human.allow_remote: true to mean it, or use 127.0.0.1 "
                           "(and an SSH tunnel)");
  }
  std::unique_ptr<HumanLabelServer> s(new HumanLabelServer(options, std::move(on_ranking)));
  if (s->options_.token.empty()) {
    CLRVIS_ASSIGN_OR_RETURN(s->options_.token, PageGuard::NewToken());
  }
  s->guard_ = std::make_unique<PageGuard>(s->options_.token, options.host);
  s->server_->set_payload_max_length(options.max_body_bytes);
  // cpp-httplib's default also sets SO_REUSEPORT, with which a second process could bind the
  // port and take half of the connections: reusing an address in TIME_WAIT is all that is needed
  s->server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  s->Routes();
  s->port_ = options.port == 0
                 ? s->server_->bind_to_any_port(options.host)
                 : (s->server_->bind_to_port(options.host, options.port) ? options.port : -1);
  if (s->port_ <= 0) {
    return Unavailable("cannot listen on " + options.host + ":" + std::to_string(options.port) +
                       ": the port is in use (another labeler?) or the address is not this "
                       "machine's");
  }
  if (!IsLoopbackHost(options.host)) {
    std::fprintf(stderr,
                 "labeler: the labeling page listens on %s:%d for other machines; its traffic, "
                 "the token included, is plaintext HTTP\n",
                 options.host.c_str(), s->port_);
  }
  HumanLabelServer* self = s.get();
  s->thread_ = std::thread([self] {
    self->server_->listen_after_bind();
    self->listen_ended_.store(true);
  });
  // cpp-httplib's stop() is a no-op before its loop runs, and the loop would then never end:
  // return only once it runs (or has ended), so the destructor's stop() always ends it
  while (!s->server_->is_running() && !s->listen_ended_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!s->server_->is_running()) {
    return Unavailable("the HTTP server on " + options.host + ":" + std::to_string(s->port_) +
                       " stopped as it started");
  }
  return s;
}

HumanLabelServer::~HumanLabelServer() {
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string HumanLabelServer::Url() const { return Address() + "?token=" + options_.token; }

std::string HumanLabelServer::Address() const {
  const bool v6 = options_.host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + options_.host + "]" : options_.host) + ":" +
         std::to_string(port_) + "/";
}

HumanLabelServer::Counters HumanLabelServer::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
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
  const auto count = [this](uint64_t Counters::*counter) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(counters_.*counter);
  };
  // before any route: the Host, and the first load's token traded for the cookie
  server_->set_pre_routing_handler(
      [this, count](const httplib::Request& req, httplib::Response& res) {
        using Handled = httplib::Server::HandlerResponse;
        if (!guard_->HostAllowed(req.get_header_value("Host"))) {
          count(&Counters::forbidden);
          Reply(res, 403,
                "this server does not answer for the host '" + req.get_header_value("Host") + "'");
          return Handled::Handled;
        }
        if (!req.has_param("token")) return Handled::Unhandled;
        if (req.path != "/" && req.path != "/index.html") {
          count(&Counters::unauthorised);
          Reply(res, 403, "the token goes in the page's address only; the page then uses a cookie");
          return Handled::Handled;
        }
        if (!guard_->TokenIs(req.get_param_value("token"))) {
          count(&Counters::unauthorised);
          Reply(res, 403, "a valid token is required");
          return Handled::Handled;
        }
        res.set_header("Set-Cookie", guard_->SessionCookie());
        res.set_redirect("/", 303);  // the token leaves the address bar and the history
        return Handled::Handled;
      });
  server_->set_post_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    for (const auto& [name, value] : PageGuard::SecurityHeaders()) res.set_header(name, value);
    if (req.path.rfind("/api/", 0) == 0) res.set_header("Cache-Control", "no-store");
  });
  auto authorised = [this, count](const httplib::Request& req, httplib::Response& res) {
    if (guard_->Authorised(req.get_header_value("Cookie"), req.get_header_value("Authorization"))) {
      return true;
    }
    count(&Counters::unauthorised);
    Reply(res, 403, "open the page with the link the labeler printed (its token)");
    return false;
  };
  server_->Get("/api/map", [this, authorised](const httplib::Request& req, httplib::Response& res) {
    if (!authorised(req, res)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!has_map_) return Reply(res, 404, "there is no map yet");
    if (!map_served_) {
      map_served_ = true;
      first_served_ = std::chrono::steady_clock::now();
    }
    res.set_content(map_json_, "application/json");
  });
  server_->Get(R"(/api/image/(\d+))", [this, authorised](const httplib::Request& req,
                                                         httplib::Response& res) {
    if (!authorised(req, res)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = index_.find(req.matches[1].str());
    if (it == index_.end()) return Reply(res, 404, "no such state on this round's map");
    const auto& png = states_[it->second].png;
    res.set_content(reinterpret_cast<const char*>(png.data()), png.size(), "image/png");
  });
  server_->Post("/api/ranking", [this, authorised, count](const httplib::Request& req,
                                                          httplib::Response& res) {
    if (!authorised(req, res)) return;
    if (!PageGuard::FromThePage(req.get_header_value(PageGuard::kPageHeader))) {
      count(&Counters::forbidden);
      return Reply(res, 403,
                   std::string("a ranking comes from the page (") + PageGuard::kPageHeader + ": " +
                       PageGuard::kPageHeaderValue + ")");
    }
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
  if (!options_.static_dir.empty()) {
    server_->set_mount_point("/", options_.static_dir);
    return;
  }
  // the page itself carries no data: it is served without the token, its API calls carry the
  // cookie
  server_->Get(R"(/|/index\.html|/app\.js|/app\.css)", [](const httplib::Request& req,
                                                          httplib::Response& res) {
    const WebAsset* asset = FindWebAsset(req.path);
    if (asset == nullptr) return Reply(res, 404, "no such page");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(reinterpret_cast<const char*>(asset->data), asset->size, asset->content_type);
  });
}

}  // namespace clrvis
