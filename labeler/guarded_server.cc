#include "labeler/guarded_server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <cstdio>
#include <nlohmann/json.hpp>

namespace clrvis {

void GuardedHttpServer::Reply(httplib::Response& res, int status, const std::string& reason) {
  res.status = status;
  res.set_content(nlohmann::json{{"error", reason}}.dump(), "application/json");
}

GuardedHttpServer::GuardedHttpServer(const GuardedServerOptions& options)
    : options_(options), server_(std::make_unique<httplib::Server>()) {}

StatusOr<std::unique_ptr<GuardedHttpServer>> GuardedHttpServer::Create(
    const GuardedServerOptions& options) {
  if (!IsLoopbackHost(options.host) && !options.allow_remote) {
    return InvalidArgument(options.what + " would listen on '" + options.host +
                           "', which other machines can reach, over plaintext HTTP: set " +
                           options.allow_remote_how +
                           " to mean it, or use 127.0.0.1 (and an SSH tunnel)");
  }
  std::unique_ptr<GuardedHttpServer> s(new GuardedHttpServer(options));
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
  GuardedHttpServer* self = s.get();
  // before any route: the Host, and the first load's token traded for the cookie
  s->server_->set_pre_routing_handler([self](const httplib::Request& req, httplib::Response& res) {
    using Handled = httplib::Server::HandlerResponse;
    if (!self->guard_->HostAllowed(req.get_header_value("Host"))) {
      self->CountForbidden();
      Reply(res, 403,
            "this server does not answer for the host '" + req.get_header_value("Host") + "'");
      return Handled::Handled;
    }
    if (!req.has_param("token")) return Handled::Unhandled;
    auto refuse = [&](const std::string& why) {
      std::lock_guard<std::mutex> lock(self->mutex_);
      ++self->counters_.unauthorised;
      Reply(res, 403, why);
      return Handled::Handled;
    };
    if (req.path != "/" && req.path != "/index.html") {
      return refuse("the token goes in the page's address only; the page then uses a cookie");
    }
    if (!self->guard_->TokenIs(req.get_param_value("token"))) {
      return refuse("a valid token is required");
    }
    res.set_header("Set-Cookie", self->guard_->SessionCookie());
    res.set_redirect("/", 303);  // the token leaves the address bar and the history
    return Handled::Handled;
  });
  s->server_->set_post_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    for (const auto& [name, value] : PageGuard::SecurityHeaders()) res.set_header(name, value);
    if (req.path.rfind("/api/", 0) == 0) res.set_header("Cache-Control", "no-store");
  });
  s->port_ = options.port == 0
                 ? s->server_->bind_to_any_port(options.host)
                 : (s->server_->bind_to_port(options.host, options.port) ? options.port : -1);
  if (s->port_ <= 0) {
    return Unavailable("cannot listen on " + options.host + ":" + std::to_string(options.port) +
                       " for " + options.what +
                       ": the port is in use or the address is not this machine's");
  }
  if (!IsLoopbackHost(options.host)) {
    std::fprintf(stderr,
                 "%s listens on %s:%d for other machines; its traffic, the token included, is "
                 "plaintext HTTP\n",
                 options.what.c_str(), options.host.c_str(), s->port_);
  }
  return s;
}

Status GuardedHttpServer::Listen() {
  thread_ = std::thread([this] {
    server_->listen_after_bind();
    listen_ended_.store(true);
  });
  // cpp-httplib's stop() is a no-op before its loop runs, and the loop would then never end:
  // return only once it runs (or has ended), so the destructor's stop() always ends it
  while (!server_->is_running() && !listen_ended_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!server_->is_running()) {
    return Unavailable("the HTTP server on " + options_.host + ":" + std::to_string(port_) +
                       " stopped as it started");
  }
  return Status::Ok();
}

GuardedHttpServer::~GuardedHttpServer() {
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

bool GuardedHttpServer::Authorised(const httplib::Request& req, httplib::Response& res,
                                   const char* how) {
  if (guard_->Authorised(req.get_header_value("Cookie"), req.get_header_value("Authorization"))) {
    return true;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.unauthorised;
  }
  Reply(res, 403, how);
  return false;
}

void GuardedHttpServer::CountForbidden() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.forbidden;
}

std::string GuardedHttpServer::Url() const { return Address() + "?token=" + options_.token; }

std::string GuardedHttpServer::Address() const {
  const bool v6 = options_.host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + options_.host + "]" : options_.host) + ":" +
         std::to_string(port_) + "/";
}

GuardedHttpServer::Counters GuardedHttpServer::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

}  // namespace clrvis
