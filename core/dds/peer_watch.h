// PeerWatch: discovery that recovers. A node has to meet every role it works with
// (core/dds/roles.h PeersOf: on every topic it shares with the role, its endpoint matched with
// one of a participant of that role, RolesMetOnEveryTopic; with DDS Security endpoints match
// only once the two participants' handshake is done, and each pair on its own after it) within
// a deadline of its participant's creation. Past the deadline with a role never met, Check()
// says the discovery stalled (kUnavailable, naming the roles): the node's runner makes the node
// again with a new participant, whose handshakes start anew (deploy/cli/cmd_nodes.cc). Fast DDS
// 2.9 retries no handshake, so a handshake that stalled stays stalled without this. Once every
// role was met the watch never fires again: a peer that dies later is the supervisor's and the
// learner's to handle. A replayer meets every role (it speaks for those it recorded).
//
// Plain logic: the matched roles come from a function (Participant::MatchedRoles), time from an
// injected clock. Not thread-safe.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/clock.h"
#include "core/node_report.h"
#include "core/status.h"

namespace clrvis::dds {

class PeerWatch {
 public:
  using MatchedRoles = std::function<std::vector<std::string>()>;
  // What a node knows of a role's participants: how many it discovered (with DDS Security:
  // authenticated), and whether one of them gives up first when their endpoints do not match
  // (the pair's participant of the greater GUID prefix does, if it watches this node's role;
  // see Deadline()).
  struct Seen {
    int participants = 0;
    bool peer_restarts_first = false;
  };
  using Discovered = std::function<Seen(const std::string& role)>;
  // what a stall's message says of a role not met (e.g. which of its topics matched nothing)
  using DescribeMissing = std::function<std::string(const std::string& role)>;
  // `deadline_s` 0: never stalls. `restarts`: the participants the node gave up before this one
  // (for its status, and the deadline: see Deadline()).
  PeerWatch(std::vector<std::string> needed, double deadline_s, const Clock* clock,
            MatchedRoles matched, int restarts = 0, Discovered discovered = nullptr,
            DescribeMissing describe = nullptr);

  // Ok while every needed role is matched or was within the deadline; then kUnavailable
  // naming the roles not matched.
  Status Check();
  bool stalled() const { return stalled_; }
  bool all_met() const { return missing_.empty(); }
  // the roles not matched (as of the last Check), in the order given
  const std::vector<std::string>& missing() const { return missing_; }
  // seconds the longest-missing of them has been missing (0 if none is)
  double waited_s() const;
  // "waiting 12 s for its embedder, labeler to match", or "" once all were met
  std::string Waiting() const;
  int restarts() const { return restarts_; }
  // The deadline that applies now. When a participant of every role not met was discovered (an
  // endpoint that did not match: Fast DDS 2.9.1 loses one now and then when secure
  // participants start together, and a new participant is the cure however often it is
  // needed): `deadline_s`, or half as long again if a peer of one of them gives up first —
  // both ends of a stalled pair see it at the same moment, and if both made new participants
  // at once they would start together again, the start that stalls; the half is for the
  // peer's new participant to match, and bounds the wait when only this end saw the stall (one
  // side of a pair can match without the other). Otherwise
  // DeadlineAfter(deadline_s, restarts) (peers not up, unreachable, or a handshake that takes
  // longer over a poor link: a node must not give up its handshakes for ever).
  double Deadline() const;

 private:
  std::vector<std::string> needed_, missing_;
  double deadline_s_;
  const Clock* clock_;
  MatchedRoles matched_;
  Discovered discovered_;
  DescribeMissing describe_;
  double started_s_;
  std::map<std::string, double> met_s_;  // when each role was last matched (or the start)
  int restarts_;
  bool stalled_ = false;
  static constexpr double kCheckSeconds = 0.25;  // between two looks at the matched roles
  double last_check_s_ = -1e300;
};

// The roles of PeersOf(`role`) met on every topic they share with it (SharedTopics), given the
// roles matched on each topic's endpoints (`matched_on`), and "replayer" first if one is matched
// on any (`anywhere`): a replayer meets every role.
std::vector<std::string> RolesMetOnEveryTopic(
    const std::string& role,
    const std::function<std::vector<std::string>(const std::string& topic)>& matched_on,
    const std::vector<std::string>& anywhere);

// What a recorder of `topics` (core/dds/recorder.h) has to meet: the node roles that may publish
// one of them, in the table's order; and of those, the ones matched (`matched_on`) on every one
// of `topics` they may publish ("replayer" first if one is matched on any: it speaks for all).
std::vector<std::string> NodePublishersOf(const std::vector<std::string>& topics);
std::vector<std::string> PublishersMetOnTopics(
    const std::vector<std::string>& topics,
    const std::function<std::vector<std::string>(const std::string& topic)>& matched_on,
    const std::vector<std::string>& anywhere);

class Participant;
// The watch of a node of `role` over `participant`: PeersOf(role), its matched roles, the
// restarts its options say, and `deadline_s` (0: it never stalls).
std::unique_ptr<PeerWatch> WatchPeersOf(Participant* participant, const std::string& role,
                                        double deadline_s, const Clock* clock);

// The watch of a recorder of `topics` over `participant`: NodePublishersOf(topics), met by
// PublishersMetOnTopics, the restarts its options say, and `deadline_s` (0: it never stalls).
std::unique_ptr<PeerWatch> WatchPublishersOf(Participant* participant,
                                             const std::vector<std::string>& topics,
                                             double deadline_s, const Clock* clock);

// What a node's status says of the watch: the counter discovery_restarts; past 10 s with a role
// not met, DEGRADED, its detail saying which it waits for (a node never reports ok while it
// waits).
void AddPeerWaiting(const PeerWatch& watch, NodeReport* report);

// The discovery deadline of a node's participant after `restarts` new ones when a role it needs
// was not even discovered: `deadline_s` doubled with each, at most 8x (20, 40, 80, 160 s): on a
// link so lossy that meeting every role takes longer than the deadline, a node must not throw
// away its handshakes for ever.
double DeadlineAfter(double deadline_s, int restarts);

// Seconds a node waits before its `restarts`-th new participant: 2, 4, 8, ... at most 60.
int BackOffSeconds(int restarts);
// Sleeps `seconds`, waking early once *stop (if given) is set.
void SleepUnless(int seconds, const std::atomic<bool>* stop);

// Whether a node's Run() ended because its discovery stalled (PeerWatch::Check's status).
bool IsDiscoveryStall(const Status& status);

}  // namespace clrvis::dds
