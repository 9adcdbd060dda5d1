#include "core/dds/peer_watch.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "core/dds/participant.h"
#include "core/dds/roles.h"

namespace clrvis::dds {
namespace {

constexpr char kStallPrefix[] = "discovery stalled: ";

std::string Joined(const std::vector<std::string>& roles) {
  std::string out;
  for (const std::string& r : roles) out += (out.empty() ? "" : ", ") + r;
  return out;
}

}  // namespace

PeerWatch::PeerWatch(std::vector<std::string> needed, double deadline_s, const Clock* clock,
                     MatchedRoles matched, int restarts)
    : needed_(std::move(needed)),
      missing_(needed_),
      deadline_s_(deadline_s),
      clock_(clock),
      matched_(std::move(matched)),
      started_s_(clock->Seconds()),
      restarts_(restarts) {
  for (const std::string& role : needed_) met_s_[role] = started_s_;
}

Status PeerWatch::Check() {
  const double now = clock_->Seconds();
  // nodes call it from their loops (an actor's every step slice): a look a quarter second
  if (now - last_check_s_ < kCheckSeconds) return Status::Ok();
  last_check_s_ = now;
  const std::vector<std::string> matched = matched_();
  const bool replayer = std::find(matched.begin(), matched.end(), "replayer") != matched.end();
  missing_.clear();
  bool late = false;
  for (const std::string& role : needed_) {
    if (replayer || std::find(matched.begin(), matched.end(), role) != matched.end()) {
      met_s_[role] = now;
    } else {
      missing_.push_back(role);
      late |= now - met_s_[role] > deadline_s_;
    }
  }
  if (!late || deadline_s_ <= 0) return Status::Ok();
  stalled_ = true;
  return Unavailable(std::string(kStallPrefix) + "not every topic shared with " + Joined(missing_) +
                     " matched an endpoint of its participants for " +
                     std::to_string(static_cast<int>(deadline_s_)) +
                     " s (dds.discovery_deadline_s): the peers are not up, cannot be reached, or "
                     "a DDS Security handshake never finished");
}

double PeerWatch::waited_s() const {
  double longest = 0;
  for (const std::string& role : missing_) {
    longest = std::max(longest, clock_->Seconds() - met_s_.at(role));
  }
  return longest;
}

std::string PeerWatch::Waiting() const {
  if (missing_.empty()) return "";
  return "waiting " + std::to_string(static_cast<int>(waited_s())) + " s for its " +
         Joined(missing_) + " to match";
}

std::vector<std::string> RolesMetOnEveryTopic(
    const std::string& role,
    const std::function<std::vector<std::string>(const std::string& topic)>& matched_on,
    const std::vector<std::string>& anywhere) {
  const auto has = [](const std::vector<std::string>& roles, const std::string& r) {
    return std::find(roles.begin(), roles.end(), r) != roles.end();
  };
  std::vector<std::string> met;
  if (has(anywhere, "replayer")) met.push_back("replayer");
  std::map<std::string, std::vector<std::string>> on;  // each topic looked at once
  for (const std::string& peer : PeersOf(role)) {
    bool all = true;
    for (const std::string& topic : SharedTopics(role, peer)) {
      if (on.count(topic) == 0) on[topic] = matched_on(topic);
      all = all && has(on[topic], peer);
    }
    if (all) met.push_back(peer);
  }
  return met;
}

std::unique_ptr<PeerWatch> WatchPeersOf(Participant* participant, const std::string& role,
                                        double deadline_s, const Clock* clock) {
  const int restarts = participant->options().discovery_restarts;
  return std::make_unique<PeerWatch>(
      PeersOf(role), DeadlineAfter(deadline_s, restarts), clock,
      [participant, role] {
        return RolesMetOnEveryTopic(
            role, [participant](const std::string& t) { return participant->MatchedRolesOn(t); },
            participant->MatchedRoles());
      },
      restarts);
}

double DeadlineAfter(double deadline_s, int restarts) {
  return deadline_s * static_cast<double>(1 << std::min(std::max(restarts, 0), 3));
}

void AddPeerWaiting(const PeerWatch& watch, NodeReport* report) {
  report->Add("discovery_restarts", static_cast<uint64_t>(watch.restarts()));
  if (watch.all_met() || watch.waited_s() <= 10) return;
  report->health = Health::kDegraded;
  report->detail = watch.Waiting() + (report->detail.empty() ? "" : "; " + report->detail);
}

int BackOffSeconds(int restarts) { return std::min(60, 1 << std::min(std::max(restarts, 1), 6)); }

void SleepUnless(int seconds, const std::atomic<bool>* stop) {
  for (int k = 0; k < seconds * 10 && !(stop != nullptr && stop->load()); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

bool IsDiscoveryStall(const Status& status) {
  return status.code() == StatusCode::kUnavailable && status.message().rfind(kStallPrefix, 0) == 0;
}

}  // namespace clrvis::dds
