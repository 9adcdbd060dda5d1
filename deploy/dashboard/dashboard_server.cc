#include "deploy/dashboard/dashboard_server.h"

#include <httplib.h>

#include "deploy/dashboard/dashboard_assets.h"

namespace clrvis::cli {

StatusOr<std::unique_ptr<DashboardServer>> DashboardServer::Start(const DashboardOptions& options,
                                                                  DashboardSources sources) {
  std::unique_ptr<DashboardServer> d(new DashboardServer(std::move(sources)));
  GuardedServerOptions http;
  http.what = "the dashboard";
  http.cookie_role = "dashboard";
  http.host = options.host;
  http.port = options.port;
  http.token = options.token;
  http.allow_remote = options.allow_remote;
  http.allow_remote_how = "--dashboard-allow-remote";
  http.max_body_bytes = 4096;  // it takes no bodies
  CLRVIS_ASSIGN_OR_RETURN(d->http_, GuardedHttpServer::Create(http));
  d->Routes();
  CLRVIS_RETURN_IF_ERROR(d->http_->Listen());
  return d;
}

DashboardServer::~DashboardServer() { http_.reset(); }

void DashboardServer::Heard(const std::string& writer, const std::string& host, NodeReport report,
                            const std::string& identity) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = NodeTable::Clock::now();
  nodes_.Add(writer, host, std::move(report), now, identity);
  nodes_.Forget(now);
}

uint64_t DashboardServer::states_served() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return served_;
}

void DashboardServer::Routes() {
  httplib::Server& server = http_->http();
  server.Get("/api/state", [this](const httplib::Request& req, httplib::Response& res) {
    if (!http_->Authorised(req, res, "open the dashboard with the link clrvis run printed")) {
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ++served_;
    res.set_content(DashboardJson(sources_, nodes_, NodeTable::Clock::now()), "application/json");
  });
  http_->ServePage(FindDashboardAsset);
  const auto refuse = [](const httplib::Request&, httplib::Response& res) {
    GuardedHttpServer::Reply(res, 405, "the dashboard only answers GET");
  };
  server.Post(".*", refuse);
  server.Put(".*", refuse);
  server.Delete(".*", refuse);
  server.Patch(".*", refuse);
}

}  // namespace clrvis::cli
