// HumanLabelServer: the HTTP side of the human labeler. Serves the round's map (state ids and
// 2-D points; never the oracle reward) and each state's rendered image, and takes the ranking
// a person submits. Who may use it is GuardedHttpServer's (core/http/guarded_server.h: 127.0.0.1
// by default, the run's token once in the URL and then as a cookie, this server's own Host,
// security headers on every answer, the port not shared), and POSTs must carry the page's
// header (PageGuard). Request bodies are limited in size; every field of a submitted ranking is
// validated (known state ids of the current round, no state twice, at least two non-empty
// clusters, plausible seconds) and a bad request gets a 4xx with the reason and changes
// nothing.
//
// Threads: cpp-httplib answers on its own threads. A valid ranking is handed to `on_ranking`
// synchronously, one at a time, with the observations of the states it ranks (the map's, never
// sent to the page); the 200 is sent only after it returned OK (it persists and
// publishes), so a person who saw "submitted" never loses the ranking. Map updates may come
// from any thread.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "core/feedback.h"
#include "core/http/guarded_server.h"
#include "core/ranking_log.h"
#include "core/status.h"

namespace clrvis {

struct HumanServerOptions {
  std::string host = "127.0.0.1";
  int port = 0;                     // 0: any free port
  std::string token;                // empty: a new one (PageGuard::NewToken)
  bool allow_remote = false;        // a host that is not a loopback address needs it
  size_t max_body_bytes = 1 << 20;  // rankings of 2000 ids are ~30 KB
  std::string labeler_id = "human-0";
};

struct HumanMapState {
  std::string id;  // decimal state id as the page sees it
  float x = 0, y = 0;
  std::vector<uint8_t> png;
  std::vector<float> state;  // the observation: logged with a ranking of it, never served
};

class HumanLabelServer {
 public:
  using RankingSink = std::function<Status(const ClusterRanking&, const StateObservations&)>;
  static StatusOr<std::unique_ptr<HumanLabelServer>> Start(const HumanServerOptions& options,
                                                           RankingSink on_ranking);
  ~HumanLabelServer();

  // Replaces the map on display (a new round). The clock of the round's human time starts
  // when the page first fetches it.
  void SetMap(uint32_t round, std::vector<HumanMapState> states);

  int port() const { return http_->port(); }
  const std::string& token() const { return http_->token(); }
  std::string Url() const;      // with the token: for the person's terminal only
  std::string Address() const;  // without it: for logs

  struct Counters {
    // rejected: a bad ranking; unauthorised: no valid token; forbidden: a foreign Host, or a
    // POST without the page's header
    uint64_t accepted = 0, rejected = 0, unauthorised = 0, forbidden = 0;
  };
  Counters counters() const;

 private:
  HumanLabelServer(const HumanServerOptions& options, RankingSink sink);
  void Routes();
  // 0 and the ranking on success; else the HTTP status and reason
  std::pair<int, std::string> Parse(const std::string& body, ClusterRanking* out);

  HumanServerOptions options_;
  RankingSink sink_;

  mutable std::mutex mutex_;  // guards everything below
  bool has_map_ = false;
  uint32_t round_ = 0;
  std::vector<HumanMapState> states_;
  std::unordered_map<std::string, size_t> index_;
  std::string map_json_;
  bool map_served_ = false;
  std::chrono::steady_clock::time_point first_served_;
  bool answered_ = false;
  Counters counters_;  // accepted and rejected (the rest are http_'s)
  std::mutex sink_mutex_;
  std::unique_ptr<GuardedHttpServer> http_;  // last: stopped before what its routes use goes
};

}  // namespace clrvis
