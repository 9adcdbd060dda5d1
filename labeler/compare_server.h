// HumanCompareServer: the HTTP side of DRLHP with a person. It serves the round's pairs of
// states (ids only; never an oracle reward) and each state's rendered frame, and takes the
// person's answer to each pair: left (the first state is better), right, equal or skip. Who may
// use it is GuardedHttpServer's, as for the labeling page (core/http/guarded_server.h: the run's
// token, then a cookie; this server's own Host; the page's header on POSTs); the page is the
// labeling page's, which asks GET /api/task what to show.
//   GET  /api/task           {"task": "compare"}
//   GET  /api/pairs          {"round": R, "pairs": [{"index": I, "first": "A", "second": "B",
//                            "answered": false}, ...]}
//   GET  /api/image/ID       the state's PNG
//   POST /api/comparison     {"round": R, "index": I, "choice": "left", "seconds": S}
// An answer is checked field by field (the round on display, one of its pairs not answered yet:
// a second tab answering a pair the first did gets 409; a known choice; seconds > 0 that fit the
// time since the pairs were first served: the round's answered seconds may not pass it by more
// than 5 s) and a bad one gets a 4xx with the reason and changes nothing. A valid answer is
// handed to `on_answer` synchronously, one at a time, with both states' observations; the 200
// is sent only after it returned OK (it logs durably), so an answer the page saw accepted is
// never lost. Pairs answered before (a restarted labeler's log) are marked answered.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/comparison_log.h"
#include "core/http/guarded_server.h"
#include "core/status.h"

namespace clrvis {

struct CompareServerOptions {
  std::string host = "127.0.0.1";
  int port = 0;  // 0: any free port
  std::string token;
  bool allow_remote = false;
  size_t max_body_bytes = 1 << 16;  // an answer is ~100 bytes
};

struct ComparedState {
  std::vector<uint8_t> png;
  std::vector<float> state;  // the observation: logged with an answer, never served
};

class HumanCompareServer {
 public:
  using AnswerSink = std::function<Status(const PairAnswer&)>;
  static StatusOr<std::unique_ptr<HumanCompareServer>> Start(const CompareServerOptions& options,
                                                             AnswerSink on_answer);
  ~HumanCompareServer();

  // The round's pairs (first, second state ids), the states they name and the indices of the
  // pairs answered before; replaces the round on display.
  void SetPairs(uint32_t round, std::vector<std::pair<uint64_t, uint64_t>> pairs,
                std::unordered_map<uint64_t, ComparedState> states, std::set<int> answered);

  int port() const { return http_->port(); }
  const std::string& token() const { return http_->token(); }
  std::string Url() const { return http_->Url(); }
  std::string Address() const { return http_->Address(); }

  struct Counters {
    uint64_t accepted = 0, rejected = 0, unauthorised = 0, forbidden = 0;
  };
  Counters counters() const;

 private:
  HumanCompareServer(const CompareServerOptions& options, AnswerSink sink)
      : options_(options), sink_(std::move(sink)) {}
  void Routes();
  // 0 and the answer on success; else the HTTP status and reason (under mutex_)
  std::pair<int, std::string> Parse(const std::string& body, PairAnswer* out);

  CompareServerOptions options_;
  AnswerSink sink_;

  mutable std::mutex mutex_;  // guards everything below
  bool has_pairs_ = false;
  uint32_t round_ = 0;
  std::vector<std::pair<uint64_t, uint64_t>> pairs_;
  std::unordered_map<uint64_t, ComparedState> states_;
  std::set<int> answered_;
  double answered_seconds_ = 0;  // of the answers given since the pairs were first served
  bool served_ = false;
  std::chrono::steady_clock::time_point first_served_;
  Counters counters_;
  std::mutex sink_mutex_;
  std::unique_ptr<GuardedHttpServer> http_;  // last: stopped before what its routes use goes
};

}  // namespace clrvis
