#include "labeler/compare_server.h"

#include <httplib.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "labeler/web_assets.h"

namespace clrvis {

StatusOr<std::unique_ptr<HumanCompareServer>> HumanCompareServer::Start(
    const CompareServerOptions& options, AnswerSink on_answer) {
  std::unique_ptr<HumanCompareServer> s(new HumanCompareServer(options, std::move(on_answer)));
  GuardedServerOptions http;
  http.what = "the comparison page";
  http.cookie_role = "labeler";
  http.host = options.host;
  http.port = options.port;
  http.token = options.token;
  http.allow_remote = options.allow_remote;
  http.allow_remote_how = "labeler.human.allow_remote: true";
  http.max_body_bytes = options.max_body_bytes;
  CLRVIS_ASSIGN_OR_RETURN(s->http_, GuardedHttpServer::Create(http));
  s->options_.token = s->http_->token();
  s->Routes();
  CLRVIS_RETURN_IF_ERROR(s->http_->Listen());
  return s;
}

HumanCompareServer::~HumanCompareServer() { http_.reset(); }

HumanCompareServer::Counters HumanCompareServer::counters() const {
  const GuardedHttpServer::Counters http = http_->counters();
  std::lock_guard<std::mutex> lock(mutex_);
  Counters c = counters_;
  c.unauthorised = http.unauthorised;
  c.forbidden = http.forbidden;
  return c;
}

void HumanCompareServer::SetPairs(uint32_t round, std::vector<std::pair<uint64_t, uint64_t>> pairs,
                                  std::unordered_map<uint64_t, ComparedState> states,
                                  std::set<int> answered) {
  std::lock_guard<std::mutex> lock(mutex_);
  has_pairs_ = true;
  round_ = round;
  pairs_ = std::move(pairs);
  states_ = std::move(states);
  answered_ = std::move(answered);
  answered_seconds_ = 0;
  served_ = false;
}

std::pair<int, std::string> HumanCompareServer::Parse(const std::string& body, PairAnswer* out) {
  const nlohmann::json j = nlohmann::json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("round") ||
      !j["round"].is_number_unsigned() || !j.contains("index") ||
      !j["index"].is_number_unsigned() || !j.contains("choice") || !j["choice"].is_string() ||
      !j.contains("seconds") || !j["seconds"].is_number()) {
    return {400,
            "expected {\"round\": n, \"index\": i, \"choice\": \"left|right|equal|skip\", "
            "\"seconds\": s}"};
  }
  auto choice = PairChoiceOf(j["choice"].get<std::string>());
  if (!choice.ok()) return {422, choice.status().message()};
  if (!has_pairs_) return {409, "there are no pairs to compare yet"};
  if (j["round"].get<uint64_t>() != round_) {
    return {409, "the answer is for round " + j["round"].dump() + ", the pairs on display are " +
                     std::to_string(round_) + "'s"};
  }
  const uint64_t index = j["index"].get<uint64_t>();
  if (index >= pairs_.size()) {
    return {422, "round " + std::to_string(round_) + " has " + std::to_string(pairs_.size()) +
                     " pairs, no pair " + std::to_string(index)};
  }
  if (answered_.count(static_cast<int>(index))) {
    return {409, "pair " + std::to_string(index) + " of round " + std::to_string(round_) +
                     " is already answered"};
  }
  const double seconds = j["seconds"].get<double>();
  const double elapsed =
      served_
          ? std::chrono::duration<double>(std::chrono::steady_clock::now() - first_served_).count()
          : 0.0;
  // the page times each pair from its display, after the server sent the pairs: together they
  // cannot be ahead of the server's clock by more than a moment
  if (!served_ || !(seconds > 0) || !std::isfinite(seconds) ||
      answered_seconds_ + seconds > elapsed + 5.0) {
    return {422, "seconds " + std::to_string(seconds) + " do not fit the " +
                     std::to_string(elapsed) + " s since the pairs were served"};
  }
  out->round = round_;
  out->index = static_cast<int>(index);
  out->first = pairs_[index].first;
  out->second = pairs_[index].second;
  out->choice = *choice;
  out->seconds = seconds;
  for (uint64_t id : {out->first, out->second}) out->states[id] = states_.at(id).state;
  return {0, ""};
}

void HumanCompareServer::Routes() {
  httplib::Server& server = http_->http();
  auto authorised = [this](const httplib::Request& req, httplib::Response& res) {
    return http_->Authorised(req, res,
                             "open the page with the link the labeler printed (its token)");
  };
  server.Get("/api/task", [authorised](const httplib::Request& req, httplib::Response& res) {
    if (!authorised(req, res)) return;
    res.set_content(R"({"task":"compare"})", "application/json");
  });
  server.Get("/api/pairs", [this, authorised](const httplib::Request& req, httplib::Response& res) {
    if (!authorised(req, res)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!has_pairs_) return GuardedHttpServer::Reply(res, 404, "there are no pairs yet");
    if (!served_) {
      served_ = true;
      first_served_ = std::chrono::steady_clock::now();
    }
    nlohmann::json pairs = nlohmann::json::array();
    for (size_t i = 0; i < pairs_.size(); ++i) {
      pairs.push_back({{"index", i},
                       {"first", std::to_string(pairs_[i].first)},
                       {"second", std::to_string(pairs_[i].second)},
                       {"answered", answered_.count(static_cast<int>(i)) > 0}});
    }
    res.set_content(nlohmann::json{{"round", round_}, {"pairs", pairs}}.dump(), "application/json");
  });
  server.Get(R"(/api/image/(\d{1,20}))",
             [this, authorised](const httplib::Request& req, httplib::Response& res) {
               if (!authorised(req, res)) return;
               std::lock_guard<std::mutex> lock(mutex_);
               const std::string id = req.matches[1].str();
               auto it = id.size() <= 19 ? states_.find(std::stoull(id)) : states_.end();
               if (it == states_.end()) {
                 return GuardedHttpServer::Reply(res, 404, "no such state in this round's pairs");
               }
               const auto& png = it->second.png;
               res.set_content(reinterpret_cast<const char*>(png.data()), png.size(), "image/png");
             });
  server.Post("/api/comparison", [this, authorised](const httplib::Request& req,
                                                    httplib::Response& res) {
    if (!authorised(req, res)) return;
    if (!http_->FromThePage(req, res, "an answer")) return;
    // one answer at a time, checked again under the lock it is applied under
    std::lock_guard<std::mutex> sink_lock(sink_mutex_);
    PairAnswer answer;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto [status, reason] = Parse(req.body, &answer);
      if (status != 0) {
        ++counters_.rejected;
        return GuardedHttpServer::Reply(res, status, reason);
      }
    }
    if (Status s = sink_(answer); !s.ok()) return GuardedHttpServer::Reply(res, 500, s.message());
    std::lock_guard<std::mutex> lock(mutex_);
    if (round_ == answer.round) {
      answered_.insert(answer.index);
      answered_seconds_ += answer.seconds;
    }
    ++counters_.accepted;
    res.set_content(
        nlohmann::json{{"accepted", true}, {"answered", answered_.size()}, {"pairs", pairs_.size()}}
            .dump(),
        "application/json");
  });
  http_->ServePage(FindLabelingPageAsset);
}

}  // namespace clrvis
