// DashboardServer: the live dashboard of a run, served by `clrvis run` (labeler/web/src/
// dashboard: built by the labeling page's build and compiled in). The page shows the oracle
// return against env steps and against human seconds (with an oracle PPO run's when given),
// the reward model's agreement per round, the latest map coloured by learned (and oracle)
// reward, and every node's health; it asks GET /api/state every 2 s
// (deploy/dashboard/dashboard_data.h) and redraws without reloading. The server is a
// GuardedHttpServer (core/http/guarded_server.h): the same token, cookie, Host and header rules as
// the labeling page, 127.0.0.1 unless allow_remote. It answers GET only (any other method: 405).
//
// Heard() takes each NodeStatus the launcher reads (any thread); the page's requests are
// answered on the server's threads.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "core/http/guarded_server.h"
#include "core/status.h"
#include "deploy/dashboard/dashboard_data.h"
#include "deploy/run/node_table.h"

namespace clrvis::cli {

struct DashboardOptions {
  std::string host = "127.0.0.1";
  int port = 0;       // 0: any free port
  std::string token;  // empty: a new one
  bool allow_remote = false;
};

class DashboardServer {
 public:
  static StatusOr<std::unique_ptr<DashboardServer>> Start(const DashboardOptions& options,
                                                          DashboardSources sources);
  ~DashboardServer();

  void Heard(const std::string& writer, const std::string& host, NodeReport report,
             const std::string& identity = "");

  std::string Url() const { return http_->Url(); }          // with the token: terminal only
  std::string Address() const { return http_->Address(); }  // without it
  int port() const { return http_->port(); }
  uint64_t states_served() const;
  GuardedHttpServer::Counters counters() const { return http_->counters(); }

 private:
  explicit DashboardServer(DashboardSources sources) : sources_(std::move(sources)) {}
  void Routes();

  DashboardSources sources_;
  mutable std::mutex mutex_;  // guards the two below
  NodeTable nodes_;
  uint64_t served_ = 0;
  std::unique_ptr<GuardedHttpServer> http_;  // last: stopped before what its routes use goes
};

}  // namespace clrvis::cli
