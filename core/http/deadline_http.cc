#include "core/http/deadline_http.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>

namespace clrvis {
namespace {

using Clock = std::chrono::steady_clock;

// Whether `sock` has `events` within `ms` (a hang-up or error counts: the next call says it).
bool Ready(socket_t sock, short events, int ms) {
  pollfd p{sock, events, 0};
  int r;
  do {
    r = ::poll(&p, 1, std::max(ms, 0));
  } while (r < 0 && errno == EINTR);
  return r > 0;
}

// The address and port of one end of `sock`: `name_of` is getpeername or getsockname.
void AddressOf(socket_t sock, int (*name_of)(int, sockaddr*, socklen_t*), std::string* ip,
               int* port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  char text[INET6_ADDRSTRLEN] = {};
  *port = 0;
  if (name_of(sock, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    if (addr.ss_family == AF_INET) {
      const auto& a = reinterpret_cast<const sockaddr_in&>(addr);
      ::inet_ntop(AF_INET, &a.sin_addr, text, sizeof(text));
      *port = ntohs(a.sin_port);
    } else if (addr.ss_family == AF_INET6) {
      const auto& a = reinterpret_cast<const sockaddr_in6&>(addr);
      ::inet_ntop(AF_INET6, &a.sin6_addr, text, sizeof(text));
      *port = ntohs(a.sin6_port);
    }
  }
  *ip = text;
}

// A connection's socket, read through a buffer (cpp-httplib reads a request's lines a byte at a
// time), each read waiting at most the read timeout and never past the current request's
// deadline; once that passed, nothing more is read or written.
class DeadlineStream : public httplib::Stream {
 public:
  DeadlineStream(socket_t sock, int read_timeout_ms, int write_timeout_ms)
      : sock_(sock), read_timeout_ms_(read_timeout_ms), write_timeout_ms_(write_timeout_ms) {}

  // A request begins: its bytes must all have come by `deadline`.
  void StartRequest(Clock::time_point deadline) {
    deadline_ = deadline;
    late_ = false;
  }
  bool late() const { return late_; }
  bool buffered() const { return pos_ < end_; }

  bool is_readable() const override {
    if (buffered()) return true;
    if (late_) return false;
    const int64_t left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline_ - Clock::now()).count();
    if (left <= 0) {
      late_ = true;
      return false;
    }
    const bool deadline_first = left <= read_timeout_ms_;
    if (Ready(sock_, POLLIN, static_cast<int>(deadline_first ? left : read_timeout_ms_))) {
      return true;
    }
    late_ = deadline_first;
    return false;
  }
  // a late request is not answered (cpp-httplib would say 400 and read on): its connection ends
  bool is_writable() const override { return !late_ && Ready(sock_, POLLOUT, write_timeout_ms_); }

  ssize_t read(char* ptr, size_t size) override {
    if (!buffered()) {
      if (!is_readable()) return -1;
      ssize_t n;
      do {
        n = ::recv(sock_, buffer_, sizeof(buffer_), 0);
      } while (n < 0 && errno == EINTR);
      if (n <= 0) return n;
      pos_ = 0;
      end_ = static_cast<size_t>(n);
    }
    const size_t k = std::min(size, end_ - pos_);
    std::memcpy(ptr, buffer_ + pos_, k);
    pos_ += k;
    return static_cast<ssize_t>(k);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    ssize_t n;
    do {
      n = ::send(sock_, ptr, size, MSG_NOSIGNAL);
    } while (n < 0 && errno == EINTR);
    return n;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    AddressOf(sock_, ::getpeername, &ip, &port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    AddressOf(sock_, ::getsockname, &ip, &port);
  }
  socket_t socket() const override { return sock_; }

 private:
  socket_t sock_;
  int read_timeout_ms_, write_timeout_ms_;
  Clock::time_point deadline_ = Clock::now();
  mutable bool late_ = false;
  char buffer_[4096];
  size_t pos_ = 0, end_ = 0;
};

int Milliseconds(time_t sec, time_t usec) { return static_cast<int>(sec * 1000 + usec / 1000); }

}  // namespace

bool DeadlineHttpServer::process_and_close_socket(socket_t sock) {
  DeadlineStream stream(sock, Milliseconds(read_timeout_sec_, read_timeout_usec_),
                        Milliseconds(write_timeout_sec_, write_timeout_usec_));
  bool ok = false;
  for (size_t left = keep_alive_max_count_; left > 0 && svr_sock_ != INVALID_SOCKET; --left) {
    // the next request's first byte, within the keep-alive timeout
    if (!stream.buffered() && !Ready(sock, POLLIN, Milliseconds(keep_alive_timeout_sec_, 0))) {
      break;
    }
    stream.StartRequest(Clock::now() + std::chrono::seconds(request_deadline_s_));
    bool closed = false;
    ok = process_request(stream, /*close_connection=*/left == 1, closed, nullptr);
    if (stream.late()) {
      ++late_;
      ok = false;
      break;
    }
    if (!ok || closed) break;
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

}  // namespace clrvis
