// GuardedHttpServer: an HTTP server (cpp-httplib) that only the holder of a run's token can
// use, for the run's web pages (the labeling page, labeler/human_server.h, and the dashboard,
// deploy/dashboard/dashboard_server.h). Bound to 127.0.0.1 by default; another address only with
// allow_remote (the traffic is plaintext). Before any route: a request whose Host is not this
// server's is refused (403, counted as forbidden), and the page's first load trades the token
// in its URL for a cookie (PageGuard: 303 to the address without it); the token anywhere else
// in a URL is refused. After every route: PageGuard's security headers, and no caching of
// /api/. Authorised() is the check the routes that carry data make. Request bodies are limited
// in size. The port is not shared (no SO_REUSEPORT): a second server on it fails to start.
//
// Slow clients (slowloris): each connection has a thread of its own, up to max_connections at
// once (beyond, they wait for one to end), so connections that trickle a request in cannot keep
// a real one waiting; a connection that sends nothing for read_timeout_s is closed, and one
// whose request has not arrived in full request_deadline_s after its first byte too
// (core/http/deadline_http.h: cpp-httplib 0.11 bounds each read only), so tricklers free their
// threads in seconds.
//
// Routes are added to http() between Create and Listen; cpp-httplib answers on its own threads.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/http/page_guard.h"
#include "core/http/web_asset.h"
#include "core/status.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace clrvis {

class DeadlineHttpServer;  // core/http/deadline_http.h

struct GuardedServerOptions {
  std::string what = "the page";     // for messages: "the labeling page", "the dashboard"
  std::string cookie_role = "page";  // in the server's cookie name (PageGuard::CookieNameOf)
  std::string host = "127.0.0.1";
  int port = 0;                  // 0: any free port
  std::string token;             // empty: a new one (PageGuard::NewToken)
  bool allow_remote = false;     // a host that is not a loopback address needs it
  std::string allow_remote_how;  // what to set to mean it ("labeler.human.allow_remote: true")
  size_t max_body_bytes = 1 << 20;
  size_t max_connections = 256;  // served at once
  int read_timeout_s = 2;        // a connection silent this long is closed
  int request_deadline_s = 10;   // a request must arrive in full this soon after its first byte
};

class GuardedHttpServer {
 public:
  // Bound to its port, not yet answering.
  static StatusOr<std::unique_ptr<GuardedHttpServer>> Create(const GuardedServerOptions& options);
  ~GuardedHttpServer();  // stops answering (waits for the server's loop to end)

  httplib::Server& http();
  // Starts answering; returns once the server's loop runs.
  Status Listen();

  // Whether the request holds the token (cookie or Authorization header); if not, answers 403
  // with how to get in and counts it.
  bool Authorised(const httplib::Request& req, httplib::Response& res, const char* how);
  void CountForbidden();
  // Whether a POST carries the page's own header (PageGuard: a page of another site cannot send
  // it, so no CSRF); if not, it is counted forbidden and answered 403 "`what` comes from the
  // page (X-Requested-With: clrvis)".
  bool FromThePage(const httplib::Request& req, httplib::Response& res, const std::string& what);
  // A JSON {"error": reason} answer.
  static void Reply(httplib::Response& res, int status, const std::string& reason);
  // Routes GET of the page's own files (/, /index.html, /app.js, /app.css) to `find` (a table
  // of core/http/web_asset.h). The page carries no data: served without the token; its API
  // calls carry the cookie.
  void ServePage(const WebAsset* (*find)(const std::string& path));

  int port() const { return port_; }
  // the name of the cookie that authorises a browser here (PageGuard::CookieNameOf)
  const std::string& cookie_name() const { return guard_->cookie_name(); }
  const std::string& token() const { return options_.token; }
  std::string Url() const;      // with the token: for the person's terminal only
  std::string Address() const;  // without it: for logs

  struct Counters {
    // unauthorised: no valid token; forbidden: a foreign Host (or a route's own refusal)
    uint64_t unauthorised = 0, forbidden = 0;
    uint64_t late = 0;  // requests that had not arrived in full by their deadline
  };
  Counters counters() const;

 private:
  explicit GuardedHttpServer(const GuardedServerOptions& options);

  GuardedServerOptions options_;
  std::unique_ptr<PageGuard> guard_;
  std::unique_ptr<DeadlineHttpServer> server_;
  std::thread thread_;
  std::atomic<bool> listen_ended_{false};
  int port_ = 0;
  mutable std::mutex mutex_;
  Counters counters_;
};

}  // namespace clrvis
