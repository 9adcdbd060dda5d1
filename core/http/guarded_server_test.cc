#include "core/http/guarded_server.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace clrvis {
namespace {

using Clock = std::chrono::steady_clock;

std::unique_ptr<GuardedHttpServer> StartServer(size_t max_connections) {
  GuardedServerOptions o;
  o.max_connections = max_connections;
  o.request_deadline_s = 2;
  auto server = GuardedHttpServer::Create(o);
  EXPECT_TRUE(server.ok()) << server.status().ToString();
  if (!server.ok()) return nullptr;
  (*server)->http().Get("/x", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("x", "text/plain");
  });
  EXPECT_TRUE((*server)->Listen().ok());
  return std::move(server).value();
}

int Connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) return -1;
  return fd;
}

// A slowloris client: a request's first line and Host, then a header a byte each 300 ms (well
// inside the server's 2 s read timeout), until the server closes the connection or 60 s pass.
// Whether the server closed it, and what it answered.
struct Trickled {
  bool closed = false;
  std::string answer;
};
Trickled Trickle(int port, std::atomic<int>* begun = nullptr) {
  Trickled t;
  const int fd = Connect(port);
  if (fd < 0) return t;
  const std::string head =
      "GET /x HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\nX-Slow: ";
  (void)::send(fd, head.data(), head.size(), MSG_NOSIGNAL);
  if (begun != nullptr) ++*begun;
  const auto give_up = Clock::now() + std::chrono::seconds(60);
  while (!t.closed && Clock::now() < give_up) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 300) > 0) {
      char buffer[512];
      const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
      if (n <= 0) t.closed = true;
      if (n > 0) t.answer.append(buffer, static_cast<size_t>(n));
      continue;
    }
    if (::send(fd, "a", 1, MSG_NOSIGNAL) != 1) t.closed = true;
  }
  ::close(fd);
  return t;
}

// cpp-httplib 0.11 bounds each read only: without the deadline this request would take 8 KB
// of header at 3 bytes a second (45 minutes) before its size limit ended it.
TEST(GuardedServerTest, ARequestTrickledInIsCutAtItsDeadline) {
  auto server = StartServer(8);
  ASSERT_TRUE(server);
  const auto start = Clock::now();
  const Trickled t = Trickle(server->port());
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_TRUE(t.closed);
  EXPECT_EQ(t.answer.find("200"), std::string::npos) << t.answer;
  EXPECT_GE(seconds, 2.0);  // not before its deadline
  EXPECT_EQ(server->counters().late, 1u);
}

// More tricklers than connection threads: they are cut at their deadlines, and a real request
// that queued behind them is answered.
TEST(GuardedServerTest, TricklersHoldNoConnectionThreadPastTheirDeadline) {
  auto server = StartServer(4);
  ASSERT_TRUE(server);
  std::atomic<int> closed{0}, begun{0};
  std::vector<std::thread> tricklers;
  for (int i = 0; i < 8; ++i) {
    tricklers.emplace_back([&] { closed += Trickle(server->port(), &begun).closed ? 1 : 0; });
  }
  // every trickler connected (in the accept queue before the real request)
  const auto limit = Clock::now() + std::chrono::seconds(30);
  while (begun.load() < 8 && Clock::now() < limit) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(begun.load(), 8);
  httplib::Client client("127.0.0.1", server->port());
  client.set_read_timeout(60, 0);
  auto res = client.Get("/x");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_GE(server->counters().late, 4u);  // it waited for the first four to be cut
  for (std::thread& t : tricklers) t.join();
  EXPECT_EQ(closed.load(), 8);
  EXPECT_EQ(server->counters().late, 8u);
}

}  // namespace
}  // namespace clrvis
