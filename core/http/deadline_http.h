// DeadlineHttpServer: cpp-httplib's server with a deadline on each request's arrival. cpp-httplib
// 0.11 bounds each read of a connection (its read timeout: 2 s of silence here), never a whole
// request, so a client that trickles its headers a byte every second held a connection thread
// for hours (8 KB per header line). Here each request must arrive in full — request line,
// headers and body — within `request_deadline_s` of its first byte; past it the reads fail, the
// connection is closed unanswered and counted (late()). The keep-alive wait between two
// requests of a connection, the read and write timeouts and the keep-alive count are the
// server's own settings (set_read_timeout, set_keep_alive_timeout, ...). Only the connection
// handling is ours (a socket stream with that deadline): parsing, routing and answering stay
// cpp-httplib's (Server::process_request).
#pragma once

#include <httplib.h>

#include <atomic>
#include <cstdint>

namespace clrvis {

class DeadlineHttpServer : public httplib::Server {
 public:
  explicit DeadlineHttpServer(int request_deadline_s) : request_deadline_s_(request_deadline_s) {}

  // requests cut at their deadline
  uint64_t late() const { return late_.load(); }

 private:
  bool process_and_close_socket(socket_t sock) override;

  const int request_deadline_s_;
  std::atomic<uint64_t> late_{0};
};

}  // namespace clrvis
