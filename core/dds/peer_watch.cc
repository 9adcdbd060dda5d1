#include "core/dds/peer_watch.h"

#include <algorithm>
#include <chrono>
#include <map>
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
                     MatchedRoles matched, int restarts, Discovered discovered,
                     DescribeMissing describe)
    : needed_(std::move(needed)),
      missing_(needed_),
      deadline_s_(deadline_s),
      clock_(clock),
      matched_(std::move(matched)),
      discovered_(std::move(discovered)),
      describe_(std::move(describe)),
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
  for (const std::string& role : needed_) {
    if (replayer || std::find(matched.begin(), matched.end(), role) != matched.end()) {
      met_s_[role] = now;
    } else {
      missing_.push_back(role);
    }
  }
  const double deadline = Deadline();
  bool late = false;
  for (const std::string& role : missing_) late |= now - met_s_[role] > deadline;
  if (!late || deadline <= 0) return Status::Ok();
  stalled_ = true;
  std::string details;
  for (const std::string& role : missing_) {
    const std::string d = describe_ ? describe_(role) : "";
    if (!d.empty()) details += (details.empty() ? " (" : "; ") + role + ": " + d;
  }
  if (!details.empty()) details += ")";
  return Unavailable(std::string(kStallPrefix) + "not every topic shared with " + Joined(missing_) +
                     " matched an endpoint of its participants for " +
                     std::to_string(static_cast<int>(deadline)) + " s (dds.discovery_deadline_s)" +
                     details +
                     ": the peers are not up, cannot be reached, or a DDS Security handshake "
                     "never finished");
}

double PeerWatch::Deadline() const {
  bool all_discovered = discovered_ != nullptr;
  bool peer_first = false;
  for (const std::string& role : missing_) {
    if (!all_discovered) break;
    const Seen seen = discovered_(role);
    all_discovered = seen.participants > 0;
    peer_first |= seen.peer_restarts_first;
  }
  if (!all_discovered) return DeadlineAfter(deadline_s_, restarts_);
  return peer_first ? 1.5 * deadline_s_ : deadline_s_;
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

namespace {

using MatchedOn = std::function<std::vector<std::string>(const std::string& topic)>;
using TopicsOf = std::function<std::vector<std::string>(const std::string& role)>;

bool Has(const std::vector<std::string>& roles, const std::string& r) {
  return std::find(roles.begin(), roles.end(), r) != roles.end();
}

// Of `roles`, those matched on every one of their topics (`topics_of`), "replayer" first if one
// is matched on any (`anywhere`): a replayer meets every role.
std::vector<std::string> MetOnTheirTopics(const std::vector<std::string>& roles,
                                          const TopicsOf& topics_of, const MatchedOn& matched_on,
                                          const std::vector<std::string>& anywhere) {
  std::vector<std::string> met;
  if (Has(anywhere, "replayer")) met.push_back("replayer");
  std::map<std::string, std::vector<std::string>> on;  // each topic looked at once
  for (const std::string& role : roles) {
    bool all = true;
    for (const std::string& topic : topics_of(role)) {
      if (on.count(topic) == 0) on[topic] = matched_on(topic);
      all = all && Has(on[topic], role);
    }
    if (all) met.push_back(role);
  }
  return met;
}

// What a stall's message says of `role`: its participants discovered (with DDS Security:
// authenticated; none points at the participants' handshake) and its `topics` that matched
// none of its endpoints (some point at endpoint discovery)
std::string DescribeUnmatched(const Participant& participant, const std::string& role,
                              const std::vector<std::string>& topics) {
  std::string unmatched;
  for (const std::string& topic : topics) {
    if (!Has(participant.MatchedRolesOn(topic), role)) {
      unmatched += (unmatched.empty() ? "" : ", ") + topic;
    }
  }
  return std::to_string(participant.DiscoveredOfRole(role).size()) +
         " participant(s) discovered, unmatched on " + unmatched;
}

// the topics of `topics` that `role` may publish
std::vector<std::string> PublishedBy(const std::string& role,
                                     const std::vector<std::string>& topics) {
  std::vector<std::string> out;
  for (const std::string& t : topics) {
    if (MayPublish(role, t)) out.push_back(t);
  }
  return out;
}

}  // namespace

std::vector<std::string> RolesMetOnEveryTopic(const std::string& role, const MatchedOn& matched_on,
                                              const std::vector<std::string>& anywhere) {
  return MetOnTheirTopics(
      PeersOf(role), [&role](const std::string& peer) { return SharedTopics(role, peer); },
      matched_on, anywhere);
}

std::vector<std::string> NodePublishersOf(const std::vector<std::string>& topics) {
  std::vector<std::string> roles;
  for (const RoleTopics& r : Roles()) {
    if (IsNodeRole(r.role) && !PublishedBy(r.role, topics).empty()) roles.push_back(r.role);
  }
  return roles;
}

std::vector<std::string> PublishersMetOnTopics(const std::vector<std::string>& topics,
                                               const MatchedOn& matched_on,
                                               const std::vector<std::string>& anywhere) {
  return MetOnTheirTopics(
      NodePublishersOf(topics),
      [&topics](const std::string& role) { return PublishedBy(role, topics); }, matched_on,
      anywhere);
}

std::unique_ptr<PeerWatch> WatchPublishersOf(Participant* participant,
                                             const std::vector<std::string>& topics,
                                             double deadline_s, const Clock* clock) {
  return std::make_unique<PeerWatch>(
      NodePublishersOf(topics), deadline_s, clock,
      [participant, topics] {
        return PublishersMetOnTopics(
            topics, [participant](const std::string& t) { return participant->MatchedRolesOn(t); },
            participant->MatchedRoles());
      },
      participant->options().discovery_restarts,
      [participant](const std::string& role) {
        // no node watches a recorder: none of them gives up first
        return PeerWatch::Seen{static_cast<int>(participant->DiscoveredOfRole(role).size()), false};
      },
      [participant, topics](const std::string& role) {
        return DescribeUnmatched(*participant, role, PublishedBy(role, topics));
      });
}

std::unique_ptr<PeerWatch> WatchPeersOf(Participant* participant, const std::string& role,
                                        double deadline_s, const Clock* clock) {
  const int restarts = participant->options().discovery_restarts;
  return std::make_unique<PeerWatch>(
      PeersOf(role), deadline_s, clock,
      [participant, role] {
        return RolesMetOnEveryTopic(
            role, [participant](const std::string& t) { return participant->MatchedRolesOn(t); },
            participant->MatchedRoles());
      },
      restarts,
      [participant, role](const std::string& peer) {
        PeerWatch::Seen seen;
        const GuidPrefix self = participant->prefix();
        // a peer gives up on this node only if it watches this node's role
        const std::vector<std::string> its = PeersOf(peer);
        const bool watches = std::find(its.begin(), its.end(), role) != its.end();
        for (const GuidPrefix& p : participant->DiscoveredOfRole(peer)) {
          ++seen.participants;
          seen.peer_restarts_first |= watches && self < p;
        }
        return seen;
      },
      [participant, role](const std::string& peer) {
        return DescribeUnmatched(*participant, peer, SharedTopics(role, peer));
      });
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
