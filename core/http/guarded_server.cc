#include "core/http/guarded_server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/http/deadline_http.h"

namespace clrvis {

namespace {

// cpp-httplib's connections, each on a thread of its own up to `max` at once (threads are
// made as they are needed and kept), the rest queued: a slow client holds only its own thread
class ConnectionThreads : public httplib::TaskQueue {
 public:
  explicit ConnectionThreads(size_t max) : max_(max) {}
  ~ConnectionThreads() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    std::lock_guard<std::mutex> lock(mutex_);
    tasks_.push_back(std::move(fn));
    // a thread for every task no idle thread will take (an idle one may not have woken for
    // the task before this one yet)
    if (tasks_.size() > idle_ && threads_.size() < max_) {
      threads_.emplace_back([this] { Work(); });
    } else {
      ready_.notify_one();
    }
  }

  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
      stopping_ = true;
    }
    ready_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

 private:
  void Work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      ++idle_;
      ready_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      --idle_;
      if (tasks_.empty()) return;  // stopping, nothing left
      std::function<void()> task = std::move(tasks_.front());
      tasks_.pop_front();
      lock.unlock();
      task();  // serves the connection and closes its socket
      lock.lock();
    }
  }

  const size_t max_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> threads_;
  size_t idle_ = 0;
  bool stopping_ = false;
};

}  // namespace

void GuardedHttpServer::Reply(httplib::Response& res, int status, const std::string& reason) {
  res.status = status;
  res.set_content(nlohmann::json{{"error", reason}}.dump(), "application/json");
}

void GuardedHttpServer::ServePage(const WebAsset* (*find)(const std::string& path)) {
  server_->Get(R"(/|/index\.html|/app\.js|/app\.css)", [find](const httplib::Request& req,
                                                              httplib::Response& res) {
    const WebAsset* asset = find(req.path);
    if (asset == nullptr) return Reply(res, 404, "no such page");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(reinterpret_cast<const char*>(asset->data), asset->size, asset->content_type);
  });
}

GuardedHttpServer::GuardedHttpServer(const GuardedServerOptions& options)
    : options_(options),
      server_(std::make_unique<DeadlineHttpServer>(std::max(1, options.request_deadline_s))) {}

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
  s->server_->set_payload_max_length(options.max_body_bytes);
  const size_t max_connections = std::max<size_t>(1, options.max_connections);
  s->server_->new_task_queue = [max_connections] { return new ConnectionThreads(max_connections); };
  s->server_->set_read_timeout(options.read_timeout_s, 0);
  s->server_->set_keep_alive_timeout(options.read_timeout_s);
  // cpp-httplib's default also sets SO_REUSEPORT, with which a second process could bind the
  // port and take half of the connections: reusing an address in TIME_WAIT is all that is needed
  int listening = -1;
  s->server_->set_socket_options([&listening](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    listening = sock;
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
  // Debian's cpp-httplib listens with a backlog of 5: while slow clients wait to be accepted a
  // real one's SYN is dropped (and sent again a second later). A listening socket takes a new
  // backlog from listen() again.
  if (listening >= 0) ::listen(listening, static_cast<int>(std::max<size_t>(max_connections, 128)));
  s->server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  // the guard knows the server's port: its cookie is the server's own
  s->guard_ = std::make_unique<PageGuard>(s->options_.token, options.host,
                                          PageGuard::CookieNameOf(options.cookie_role, s->port_));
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

bool GuardedHttpServer::FromThePage(const httplib::Request& req, httplib::Response& res,
                                    const std::string& what) {
  if (PageGuard::FromThePage(req.get_header_value(PageGuard::kPageHeader))) return true;
  CountForbidden();
  Reply(res, 403,
        what + " comes from the page (" + PageGuard::kPageHeader + ": " +
            PageGuard::kPageHeaderValue + ")");
  return false;
}

std::string GuardedHttpServer::Url() const { return PageUrl(options_.host, port_, options_.token); }

std::string GuardedHttpServer::Address() const { return PageAddress(options_.host, port_); }

httplib::Server& GuardedHttpServer::http() { return *server_; }

GuardedHttpServer::Counters GuardedHttpServer::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Counters c = counters_;
  c.late = server_->late();
  return c;
}

}  // namespace clrvis
